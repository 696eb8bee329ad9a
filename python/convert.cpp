// Spec handles and array conversion for the Python module (declared in common.hpp).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "common.hpp"

namespace wrinkle::python {

namespace {

// A spec value as plain JSON data: numpy scalars (np.int64, np.float32, np.bool_) become
// Python numbers, numpy arrays lists, tuples lists. JSON cannot carry NaN or infinity, so they
// are refused here naming the field, as the C++ parser would; so is anything JSON has no form for.
py::object json_ready(py::handle x, const std::string& path) {
  // Held for the life of the process and never destroyed: a static py::object's destructor
  // would run after the interpreter has finalized.
  static const py::object& numpy_generic =
      *new py::object(py::module_::import("numpy").attr("generic"));
  static const py::object& numpy_ndarray =
      *new py::object(py::module_::import("numpy").attr("ndarray"));
  if (x.is_none() || py::isinstance<py::bool_>(x) || py::isinstance<py::str>(x) ||
      py::isinstance<py::int_>(x))
    return py::reinterpret_borrow<py::object>(x);
  if (py::isinstance<py::float_>(x)) {
    const double d = x.cast<double>();
    if (!std::isfinite(d))
      throw SpecError(path, "must be a finite number, got " + py::str(x).cast<std::string>());
    return py::float_(d);  // np.float64 is a float subclass: plain float for json
  }
  if (py::isinstance(x, numpy_generic) || py::isinstance(x, numpy_ndarray)) {
    if (py::isinstance(x, numpy_generic)) return json_ready(x.attr("item")(), path);
    return json_ready(x.attr("tolist")(), path);
  }
  if (py::isinstance<py::dict>(x)) {
    py::dict out;
    for (auto item : x.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw SpecError(path,
                        "keys must be strings, got " + py::repr(item.first).cast<std::string>());
      out[item.first] = json_ready(item.second, path + "." + item.first.cast<std::string>());
    }
    return out;
  }
  if (py::isinstance<py::list>(x) || py::isinstance<py::tuple>(x)) {
    py::list out;
    std::size_t k = 0;
    for (auto item : x) out.append(json_ready(item, path + "[" + std::to_string(k++) + "]"));
    return out;
  }
  throw SpecError(path, "expected a number, string, bool, list or dict, got " +
                            py::repr(x).cast<std::string>());
}

}  // namespace

// --- specs -------------------------------------------------------------------------------

std::string spec_text(py::handle spec, const std::string& root) {
  if (py::isinstance<py::str>(spec)) return spec.cast<std::string>();
  if (!py::isinstance<py::dict>(spec))
    throw SpecError(root, "expected a dict (or JSON text), got " +
                              py::str(py::type::of(spec)).cast<std::string>());
  return py::module_::import("json")
      .attr("dumps")(json_ready(spec, root), py::arg("allow_nan") = false)
      .cast<std::string>();
}

SurfaceHandle make_surface_handle(py::handle spec) {
  if (py::isinstance<SurfaceHandle>(spec)) return spec.cast<SurfaceHandle>();
  std::string text = spec_text(spec, "surface");
  return {make_surface_set(text), std::move(text)};
}

BumpHandle make_bump_handle(py::handle spec) {
  if (py::isinstance<BumpHandle>(spec)) return spec.cast<BumpHandle>();
  std::string text = spec_text(spec, "bump");
  return {make_displacement(text), std::move(text)};
}

// --- arrays ------------------------------------------------------------------------------

// numpy.asarray(obj, dtype=float64) for sequences and scalars, as a ValueError naming `name`.
py::array converted(py::handle obj, const char* name) {
  try {
    return py::module_::import("numpy").attr("asarray")(obj, py::arg("dtype") = "float64");
  } catch (const py::error_already_set& e) {
    throw py::value_error(std::string(name) + ": expected an array of numbers (" + e.what() + ")");
  }
}

// The library refuses a count outside 0 … 4096 (ArgumentError, a ValueError here): every call
// and thread_count check it.
BatchSettings batch(int threads) { return BatchSettings{threads}; }

void for_each_index(std::size_t n, int threads, const std::function<void(std::size_t)>& fn) {
  constexpr std::size_t kBlock = 4096;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  const int t = thread_count(threads);  // refuses a count outside 0 … 4096, whatever n is
  // No OpenMP region for one thread or one block: it runs in order (every fork()ed child too).
  if (t <= 1 || blocks <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::min <std::size_t>(t, blocks))
  for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(blocks); ++b)
    for (std::size_t i = static_cast<std::size_t>(b) * kBlock,
                     e = std::min(n, (static_cast<std::size_t>(b) + 1) * kBlock);
         i < e; ++i)
      fn(i);
}

// A 1-D float64 view of `obj`: the array itself when it is already contiguous float64. The
// dtype is compared by value (==), not identity: an unpickled array (a multiprocessing worker's
// argument) carries an equal float64 dtype that is another object.
DArray as_1d(py::handle obj, const char* name) {
  DArray a;
  if (py::isinstance<py::array>(obj)) {
    const auto in = py::reinterpret_borrow<py::array>(obj);
    if (!in.dtype().equal(py::dtype::of<double>()))
      throw py::value_error(std::string(name) + ": expected a float64 array, got dtype " +
                            py::str(in.dtype()).cast<std::string>() +
                            " (use numpy.asarray(x, dtype=float))");
    a = DArray::ensure(in);  // no copy when C-contiguous
  } else {
    a = DArray::ensure(converted(obj, name));
  }
  if (a.ndim() != 1) {
    std::string shape;
    for (py::ssize_t k = 0; k < a.ndim(); ++k)
      shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw py::value_error(std::string(name) + ": expected a 1-D array, got shape (" + shape + ")");
  }
  return a;
}

// NaN and infinity are no parameters: the CLI refuses them, and so does every array here,
// naming the first bad element ("u[3]: must be a finite number, got nan").
void check_finite(std::span<const double> x, const char* name) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw py::value_error(std::string(name) + "[" + std::to_string(i) +
                            "]: must be a finite number, got " +
                            py::str(py::float_(x[i])).cast<std::string>());
}

UV as_uv(py::handle u, py::handle v, const char* u_name, const char* v_name, bool check) {
  UV r{as_1d(u, u_name), as_1d(v, v_name), {}, {}, 0};
  if (r.u.size() != r.v.size())
    throw py::value_error(std::string(u_name) + " and " + v_name +
                          " must have the same length, got " + std::to_string(r.u.size()) +
                          " and " + std::to_string(r.v.size()));
  r.n = static_cast<std::size_t>(r.u.size());
  r.su = {r.u.data(), r.n};
  r.sv = {r.v.data(), r.n};
  if (check) check_finite(r.su, u_name), check_finite(r.sv, v_name);
  return r;
}

void rethrow_named(const UV& uv, std::exception_ptr error) {
  check_finite(uv.su, "u");
  check_finite(uv.sv, "v");
  std::rethrow_exception(error);
}

// Face indices for a multi-face surface: None for one-face surfaces, else n integers.
std::vector<int> as_faces(const SurfaceSet& s, py::handle face, std::size_t n) {
  if (face.is_none()) {
    if (s.face_count() != 1)
      throw py::value_error("face: this surface has " + std::to_string(s.face_count()) +
                            " faces; pass face=, an integer array as long as u");
    return {};
  }
  py::array_t<long long, py::array::c_style | py::array::forcecast> f;
  if (py::isinstance<py::array>(face) &&
      py::reinterpret_borrow<py::array>(face).dtype().kind() != 'i' &&
      py::reinterpret_borrow<py::array>(face).dtype().kind() != 'u')
    throw py::value_error(
        "face: expected an integer array, got dtype " +
        py::str(py::reinterpret_borrow<py::array>(face).dtype()).cast<std::string>());
  f = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(face);
  if (!f || f.ndim() != 1 || static_cast<std::size_t>(f.size()) != n) {
    PyErr_Clear();
    throw py::value_error("face: expected a 1-D integer array as long as u (" + std::to_string(n) +
                          ")");
  }
  std::vector<int> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long long x = f.data()[i];
    if (x < 0 || x >= s.face_count())
      throw py::value_error("face: index " + std::to_string(x) + " out of range (the surface has " +
                            std::to_string(s.face_count()) + " faces)");
    out[i] = static_cast<int>(x);
  }
  return out;
}

py::array_t<double> vec3_array(std::size_t n) {
  return py::array_t<double>({static_cast<py::ssize_t>(n), py::ssize_t{3}});
}
std::span<Vec3> as_vec3(py::array_t<double>& a) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  return {reinterpret_cast<Vec3*>(a.mutable_data()), static_cast<std::size_t>(a.shape(0))};
}

NormalMethod method_from(const std::string& name) { return parse_normal_method(name); }

py::array_t<float> image_to_array(const Image& img) {
  const int H = img.height(), W = img.width(), C = img.channels();
  py::array_t<float> a(
      {static_cast<py::ssize_t>(H), static_cast<py::ssize_t>(W), static_cast<py::ssize_t>(C)});
  float* o = a.mutable_data();
  for (int y = 0; y < H; ++y)  // Image row 0 is the bottom row
    std::memcpy(o + static_cast<std::size_t>(y) * static_cast<std::size_t>(W * C),
                img.data() + static_cast<std::size_t>(H - 1 - y) * static_cast<std::size_t>(W * C),
                sizeof(float) * static_cast<std::size_t>(W * C));
  return a;
}

Image array_to_image(py::handle obj) {
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || (a.ndim() != 2 && a.ndim() != 3)) {
    PyErr_Clear();
    throw py::value_error("image: expected an (H, W) or (H, W, C) array of numbers");
  }
  const int H = static_cast<int>(a.shape(0)), W = static_cast<int>(a.shape(1));
  const int C = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  Image img(W, H, C);  // ImageError (→ RuntimeError) for bad sizes
  for (int y = 0; y < H; ++y)
    std::memcpy(img.data() + static_cast<std::size_t>(H - 1 - y) * static_cast<std::size_t>(W * C),
                a.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(W * C),
                sizeof(float) * static_cast<std::size_t>(W * C));
  return img;
}

}  // namespace wrinkle::python
