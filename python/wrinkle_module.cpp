// The Python module `wrinkle`: the C++ core over numpy arrays.
//
// Inputs u, v are 1-D float64 arrays, used in place when C-contiguous (no copy); other
// sequences are converted once; an ndarray of another dtype or shape is a ValueError.
// Outputs are new numpy arrays that the C++ batch paths fill directly. Specs are dicts with
// the JSON spec's `type` and parameter names (or JSON text, or objects made once by
// wrinkle.surface / wrinkle.bump). SpecError becomes ValueError with the same message.
// The GIL is released while C++ computes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <span>
#include <string>

#include "wrinkle/wrinkle.hpp"

namespace py = pybind11;
using namespace wrinkle;

namespace {

// --- specs -------------------------------------------------------------------------------

struct SurfaceHandle {
  SurfaceSet set;
  std::string spec;
};
struct BumpHandle {
  DisplacementPtr ptr;
  std::string spec;
};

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

using DArray = py::array_t<double, py::array::c_style>;

// numpy.asarray(obj, dtype=float64) for sequences and scalars, as a ValueError naming `name`.
py::array converted(py::handle obj, const char* name) {
  try {
    return py::module_::import("numpy").attr("asarray")(obj, py::arg("dtype") = "float64");
  } catch (const py::error_already_set& e) {
    throw py::value_error(std::string(name) + ": expected an array of numbers (" + e.what() + ")");
  }
}

// A 1-D float64 view of `obj`: the array itself when it is already contiguous float64.
DArray as_1d(py::handle obj, const char* name) {
  DArray a;
  if (py::isinstance<py::array>(obj)) {
    const auto in = py::reinterpret_borrow<py::array>(obj);
    if (!in.dtype().is(py::dtype::of<double>()))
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

struct UV {
  DArray u, v;
  std::span<const double> su, sv;
  std::size_t n;
};

// NaN and infinity are no parameters: the CLI refuses them, and so does every array here,
// naming the first bad element ("u[3]: must be a finite number, got nan").
void check_finite(std::span<const double> x, const char* name) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw py::value_error(std::string(name) + "[" + std::to_string(i) +
                            "]: must be a finite number, got " +
                            py::str(py::float_(x[i])).cast<std::string>());
}

UV as_uv(py::handle u, py::handle v, const char* u_name = "u", const char* v_name = "v") {
  UV r{as_1d(u, u_name), as_1d(v, v_name), {}, {}, 0};
  if (r.u.size() != r.v.size())
    throw py::value_error(std::string(u_name) + " and " + v_name +
                          " must have the same length, got " + std::to_string(r.u.size()) +
                          " and " + std::to_string(r.v.size()));
  r.n = static_cast<std::size_t>(r.u.size());
  r.su = {r.u.data(), r.n};
  r.sv = {r.v.data(), r.n};
  check_finite(r.su, u_name);
  check_finite(r.sv, v_name);
  return r;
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

// --- functions ---------------------------------------------------------------------------

// displace_batch into a new (n, 3) array: the normals by `method`, or the points.
py::array_t<double> displace(py::handle surface, py::handle bump, py::handle u, py::handle v,
                             py::handle face, NormalMethod method, bool points) {
  const SurfaceHandle s = make_surface_handle(surface);
  const BumpHandle b = make_bump_handle(bump);
  const UV uv = as_uv(u, v);
  const std::vector<int> faces = as_faces(s.set, face, uv.n);
  py::array_t<double> out = vec3_array(uv.n);
  const std::span<Vec3> o = as_vec3(out);
  {
    py::gil_scoped_release release;
    displace_batch(s.set, b.ptr, faces, uv.su, uv.sv, method, points ? o : std::span<Vec3>{},
                   points ? std::span<Vec3>{} : o);
  }
  return out;
}

py::array_t<double> normals(py::handle surface, py::handle bump, py::handle u, py::handle v,
                            const std::string& method, py::handle face) {
  return displace(surface, bump, u, v, face, method_from(method), false);
}

py::array_t<double> displaced_points(py::handle surface, py::handle bump, py::handle u,
                                     py::handle v, py::handle face) {
  return displace(surface, bump, u, v, face, NormalMethod::exact, true);
}

// Per-point evaluation on the right face (one batch call for one-face surfaces).
template <class Fn>
void for_points(const SurfaceSet& s, const std::vector<int>& faces, const UV& uv, Fn fn) {
  for (std::size_t i = 0; i < uv.n; ++i) fn(i, s.face(faces.empty() ? 0 : faces[i]));
}

py::dict sample(py::handle surface, py::handle u, py::handle v, py::handle face) {
  const SurfaceHandle s = make_surface_handle(surface);
  const UV uv = as_uv(u, v);
  const std::vector<int> faces = as_faces(s.set, face, uv.n);
  std::vector<SurfaceSample> samples(uv.n);
  {
    py::gil_scoped_release release;
    if (faces.empty())
      s.set.faces[0]->eval_batch(uv.su, uv.sv, samples);
    else
      for_points(s.set, faces, uv,
                 [&](std::size_t i, const Surface& f) { samples[i] = f.eval(uv.su[i], uv.sv[i]); });
  }
  py::dict d;
  const auto field = [&](const char* name, Vec3 SurfaceSample::*member) {
    py::array_t<double> a = vec3_array(uv.n);
    const std::span<Vec3> o = as_vec3(a);
    for (std::size_t i = 0; i < uv.n; ++i) o[i] = samples[i].*member;
    d[name] = a;
  };
  field("p", &SurfaceSample::p);
  field("p_u", &SurfaceSample::p_u);
  field("p_v", &SurfaceSample::p_v);
  field("p_uu", &SurfaceSample::p_uu);
  field("p_uv", &SurfaceSample::p_uv);
  field("p_vv", &SurfaceSample::p_vv);
  return d;
}

py::dict frame(py::handle surface, py::handle u, py::handle v, py::handle face) {
  const SurfaceHandle s = make_surface_handle(surface);
  const UV uv = as_uv(u, v);
  const std::vector<int> faces = as_faces(s.set, face, uv.n);
  py::array_t<double> n = vec3_array(uv.n), nu = vec3_array(uv.n), nv = vec3_array(uv.n);
  py::array_t<double> J(static_cast<py::ssize_t>(uv.n)), K(static_cast<py::ssize_t>(uv.n)),
      H(static_cast<py::ssize_t>(uv.n));
  py::array_t<bool> deg(static_cast<py::ssize_t>(uv.n));
  const std::span<Vec3> on = as_vec3(n), onu = as_vec3(nu), onv = as_vec3(nv);
  double *oJ = J.mutable_data(), *oK = K.mutable_data(), *oH = H.mutable_data();
  bool* od = deg.mutable_data();
  {
    py::gil_scoped_release release;
    for_points(s.set, faces, uv, [&](std::size_t i, const Surface& surf) {
      const SurfaceFrame f = surf.frame(uv.su[i], uv.sv[i]);
      on[i] = f.n, onu[i] = f.n_u, onv[i] = f.n_v;
      oJ[i] = f.J, oK[i] = f.K, oH[i] = f.H, od[i] = f.degenerate;
    });
  }
  py::dict d;
  d["n"] = n, d["n_u"] = nu, d["n_v"] = nv, d["J"] = J, d["K"] = K, d["H"] = H,
  d["degenerate"] = deg;
  return d;
}

py::dict bump_sample(py::handle bump, py::handle u, py::handle v) {
  const BumpHandle b = make_bump_handle(bump);
  const UV uv = as_uv(u, v);
  std::vector<BumpSample> samples(uv.n);
  {
    py::gil_scoped_release release;
    b.ptr->eval_batch(uv.su, uv.sv, samples);
  }
  py::array_t<double> d(static_cast<py::ssize_t>(uv.n)), du(static_cast<py::ssize_t>(uv.n)),
      dv(static_cast<py::ssize_t>(uv.n));
  for (std::size_t i = 0; i < uv.n; ++i)
    d.mutable_data()[i] = samples[i].d, du.mutable_data()[i] = samples[i].d_u,
    dv.mutable_data()[i] = samples[i].d_v;
  py::dict r;
  r["d"] = d, r["d_u"] = du, r["d_v"] = dv;
  return r;
}

py::array_t<double> error_bound(py::handle surface, py::handle bump, py::handle u, py::handle v,
                                py::handle face) {
  const SurfaceHandle s = make_surface_handle(surface);
  const BumpHandle b = make_bump_handle(bump);
  const UV uv = as_uv(u, v);
  const std::vector<int> faces = as_faces(s.set, face, uv.n);
  py::array_t<double> out(static_cast<py::ssize_t>(uv.n));
  const std::span<double> o(out.mutable_data(), uv.n);
  {
    py::gil_scoped_release release;
    first_order_error_bound_batch(s.set, b.ptr, faces, uv.su, uv.sv, o);
  }
  return out;
}

// (n, 3) float64 view, zero-copy when contiguous.
DArray as_n3(py::handle obj, const char* name) {
  if (py::isinstance<py::array>(obj) &&
      !py::reinterpret_borrow<py::array>(obj).dtype().is(py::dtype::of<double>()))
    throw py::value_error(std::string(name) + ": expected a float64 array");
  const DArray a =
      DArray::ensure(py::isinstance<py::array>(obj) ? py::reinterpret_borrow<py::array>(obj)
                                                    : converted(obj, name));
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(name) + ": expected shape (n, 3)");
  return a;
}

py::array_t<double> angle_between_arrays(py::handle a, py::handle b) {
  const DArray x = as_n3(a, "a"), y = as_n3(b, "b");
  if (x.shape(0) != y.shape(0)) throw py::value_error("a and b must have the same number of rows");
  const std::size_t n = static_cast<std::size_t>(x.shape(0));
  check_finite({x.data(), 3 * n}, "a (flattened)");
  check_finite({y.data(), 3 * n}, "b (flattened)");
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  const Vec3* px = reinterpret_cast<const Vec3*>(x.data());
  const Vec3* py_ = reinterpret_cast<const Vec3*>(y.data());
  double* o = out.mutable_data();
  for (std::size_t i = 0; i < n; ++i) o[i] = wrinkle::angle_between(px[i], py_[i]);
  return out;
}

py::dict accuracy(py::handle surface, py::handle bump, int grid) {
  const SurfaceHandle s = make_surface_handle(surface);
  const BumpHandle b = make_bump_handle(bump);
  AccuracyReport r;
  {
    py::gil_scoped_release release;
    r = accuracy_study(s.set, b.ptr, grid);
  }
  const auto stats = [](const AngleStats& a) {
    py::dict d;
    d["max"] = a.max, d["median"] = a.median;
    return d;
  };
  py::dict d;
  d["grid"] = r.grid, d["points"] = r.points;
  d["first_order_error"] = stats(r.first_order_error), d["error_bound"] = stats(r.error_bound);
  d["perturbation"] = stats(r.perturbation), d["course_error"] = stats(r.course_error);
  d["bound_violations"] = r.bound_violations, d["max_bound_ratio"] = r.max_bound_ratio;
  d["eps"] = r.eps, d["eps_error"] = r.eps_error, d["eps_course"] = r.eps_course;
  d["slope"] = r.slope, d["course_slope"] = r.course_slope;
  return d;
}

// --- images (numpy arrays in display order: row 0 is the top row) -------------------------

py::array_t<float> image_to_array(const Image& img);

// wrinkle.render(scene) → (H, W, 4) uint8 (RGBA8 target, the default) or float32 ("target":
// "float"), row 0 at the top (as images are shown).
py::array render_scene(py::handle spec, int width, int height, int threads) {
  Scene scene = make_scene(spec_text(spec, "scene"));
  if (width > 0) scene.settings.width = width;
  if (height > 0) scene.settings.height = height;
  if (threads > 0) scene.settings.threads = threads;
  const World world{scene.objects, scene.lights, scene.environment};
  if (scene.settings.target == RenderTarget::float32) {
    Image img;
    {
      py::gil_scoped_release release;
      img = render(world, scene.view, scene.projection(), scene.settings);
    }
    return image_to_array(img);
  }
  Rgba8Image img;
  {
    py::gil_scoped_release release;
    img = render_rgba8(world, scene.view, scene.projection(), scene.settings);
  }
  const int H = img.height, W = img.width;
  py::array_t<std::uint8_t> a(
      {static_cast<py::ssize_t>(H), static_cast<py::ssize_t>(W), static_cast<py::ssize_t>(4)});
  std::uint8_t* o = a.mutable_data();
  const std::size_t row = static_cast<std::size_t>(W) * 4;
  for (int y = 0; y < H; ++y)
    std::memcpy(o + static_cast<std::size_t>(y) * row,
                img.data.data() + static_cast<std::size_t>(H - 1 - y) * row, row);
  return a;
}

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

Wrap wrap_from(const std::string& w) {
  if (w == "repeat") return Wrap::repeat;
  if (w == "clamp-to-edge") return Wrap::clamp_to_edge;
  if (w == "mirrored-repeat") return Wrap::mirrored_repeat;
  throw py::value_error("wrap: unknown value '" + w +
                        "' (repeat, clamp-to-edge or mirrored-repeat)");
}

py::array_t<float> bake(py::handle surface, py::handle bump, int size, const std::string& method,
                        const std::string& convention) {
  const SurfaceHandle s = make_surface_handle(surface);
  const BumpHandle b = make_bump_handle(bump);
  if (s.set.face_count() != 1)
    throw py::value_error("bake: normal maps are baked over a one-face surface");
  if (size < 1 || size > kMaxImageSide) throw py::value_error("size: must be from 1 to 16384");
  if (convention != "opengl" && convention != "directx")
    throw py::value_error("convention: unknown value '" + convention + "' (opengl or directx)");
  BakeOptions o;
  o.width = o.height = size;
  o.method = method_from(method);
  o.convention =
      convention == "directx" ? NormalMapConvention::directx : NormalMapConvention::opengl;
  Image img;
  {
    py::gil_scoped_release release;
    img = bake_normal_map(s.set.face(0), s.set.bump_for_face(b.ptr, 0), o);
  }
  return image_to_array(img);
}

py::array_t<double> sample_texture(py::handle image, py::handle s, py::handle t,
                                   const std::string& wrap, const std::string& filter, double lod) {
  const Texture tex(array_to_image(image));
  const UV st = as_uv(s, t, "s", "t");
  if (!std::isfinite(lod)) throw py::value_error("lod: must be a finite number");
  SamplerOptions o;
  o.wrap_s = o.wrap_t = wrap_from(wrap);
  if (filter == "nearest")
    o.filter = Filter::nearest;
  else if (filter == "bilinear")
    o.filter = Filter::bilinear;
  else if (filter == "trilinear")
    o.filter = Filter::trilinear;
  else
    throw py::value_error("filter: unknown value '" + filter +
                          "' (nearest, bilinear or trilinear)");
  py::array_t<double> out({static_cast<py::ssize_t>(st.n), py::ssize_t{4}});
  double* p = out.mutable_data();
  for (std::size_t i = 0; i < st.n; ++i) {
    const Eigen::Vector4d v = tex.sample(st.su[i], st.sv[i], o, lod);
    for (int c = 0; c < 4; ++c) p[4 * i + static_cast<std::size_t>(c)] = v[c];
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(wrinkle, m) {
  m.doc() =
      "wrinkle: exact and first-order normals of bump-mapped surfaces.\n\n"
      "Specs are dicts with a 'type' and the parameters of the JSON specs, e.g.\n"
      "{'type': 'torus', 'major_radius': 1, 'minor_radius': 0.4} and\n"
      "{'type': 'waves', 'amplitude': 0.01, 'fu': 8, 'fv': 8}. u and v are 1-D float64 arrays of\n"
      "parameters (used without copying when contiguous). Angles are in radians, lengths in\n"
      "model units. Bad specs and arrays raise ValueError.";

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SpecError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const ImageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const MeshError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const IndexError& e) {
      PyErr_SetString(PyExc_IndexError, e.what());
    } catch (const ArgumentError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const wrinkle::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  py::class_<SurfaceHandle>(m, "Surface", "A surface built once from a spec (see wrinkle.surface).")
      .def_property_readonly(
          "type",
          [](const SurfaceHandle& s) {
            return s.set.subdivision ? std::string("subdivision") : s.set.faces[0]->type();
          },
          "the spec type")
      .def_property_readonly(
          "face_count", [](const SurfaceHandle& s) { return s.set.face_count(); },
          "number of faces (1 for analytic surfaces; ptex faces for subdivision)")
      .def_property_readonly(
          "spec", [](const SurfaceHandle& s) { return s.spec; }, "the spec as JSON text")
      .def_property_readonly(
          "domain",
          [](const SurfaceHandle& s) {
            const Domain d = s.set.faces[0]->domain();
            return py::make_tuple(d.u0, d.u1, d.v0, d.v1);
          },
          "parameter domain (u0, u1, v0, v1) of each face")
      .def("__repr__", [](const SurfaceHandle& s) { return "wrinkle.Surface(" + s.spec + ")"; });
  py::class_<BumpHandle>(m, "Bump", "A displacement built once from a spec (see wrinkle.bump).")
      .def_property_readonly(
          "type", [](const BumpHandle& b) { return b.ptr->type(); }, "the spec type")
      .def_property_readonly(
          "spec", [](const BumpHandle& b) { return b.spec; }, "the spec as JSON text")
      .def("__repr__", [](const BumpHandle& b) { return "wrinkle.Bump(" + b.spec + ")"; });

  m.def("surface", &make_surface_handle, py::arg("spec"),
        "surface(spec) -> Surface\n\nBuilds a surface once from a spec dict (or JSON text), so "
        "loops do not re-parse it.");
  m.def("bump", &make_bump_handle, py::arg("spec"),
        "bump(spec) -> Bump\n\nBuilds a displacement once from a spec dict (or JSON text).");
  m.def("normals", &normals, py::arg("surface"), py::arg("bump"), py::arg("u"), py::arg("v"),
        py::arg("method") = "exact", py::arg("face") = py::none(),
        "normals(surface, bump, u, v, method='exact', face=None) -> (n, 3) float64\n\n"
        "Unit normals of the displaced surface p + d n at (u[i], v[i]). method: 'exact',\n"
        "'first-order' (Blinn), 'surface-gradient' (Mikkelsen), 'finite-difference' (oracle),\n"
        "'none' (the undisplaced n) or 'course-printed' (the course's wrong-signed formula).\n"
        "face: (n,) integer ptex face indices, required for subdivision surfaces.\n"
        "Identical, bit for bit, to `wrinkle eval` on the same inputs.");
  m.def("displaced_points", &displaced_points, py::arg("surface"), py::arg("bump"), py::arg("u"),
        py::arg("v"), py::arg("face") = py::none(),
        "displaced_points(surface, bump, u, v, face=None) -> (n, 3) float64\n\nThe points p + d n, "
        "model units.");
  m.def("sample", &sample, py::arg("surface"), py::arg("u"), py::arg("v"),
        py::arg("face") = py::none(),
        "sample(surface, u, v, face=None) -> dict\n\n"
        "'p', 'p_u', 'p_v', 'p_uu', 'p_uv', 'p_vv': (n, 3) float64, the surface and its exact\n"
        "first and second partial derivatives.");
  m.def("frame", &frame, py::arg("surface"), py::arg("u"), py::arg("v"),
        py::arg("face") = py::none(),
        "frame(surface, u, v, face=None) -> dict\n\n"
        "'n', 'n_u', 'n_v': (n, 3) unit normal and its Weingarten derivatives; 'J': (n,) area\n"
        "element |p_u x p_v|; 'K', 'H': (n,) Gaussian and mean curvature (H < 0 for outward\n"
        "convex); 'degenerate': (n,) bool, True where J = 0 (fields are interior limits).");
  m.def("bump_sample", &bump_sample, py::arg("bump"), py::arg("u"), py::arg("v"),
        "bump_sample(bump, u, v) -> dict\n\n'd', 'd_u', 'd_v': (n,) float64, the displacement and "
        "its derivatives.");
  m.def("first_order_error_bound", &error_bound, py::arg("surface"), py::arg("bump"), py::arg("u"),
        py::arg("v"), py::arg("face") = py::none(),
        "first_order_error_bound(surface, bump, u, v, face=None) -> (n,) float64\n\n"
        "An upper bound, in radians, on the angle between the first-order and exact normals.");
  m.def(
      "angle_between", &angle_between_arrays, py::arg("a"), py::arg("b"),
      "angle_between(a, b) -> (n,) float64\n\nAngles in radians between rows of two (n, 3) arrays, "
      "atan2(|a x b|, a.b): accurate at every angle (acos is not).");
  m.def(
      "accuracy", &accuracy, py::arg("surface"), py::arg("bump"), py::arg("grid") = 64,
      "accuracy(surface, bump, grid=64) -> dict\n\n"
      "The `wrinkle accuracy` study: max/median angles over a grid x grid of cell centers\n"
      "('first_order_error', 'error_bound', 'perturbation', 'course_error'), 'bound_violations',\n"
      "'max_bound_ratio', and the convergence study 'eps', 'eps_error', 'eps_course' with the\n"
      "fitted log-log 'slope' and 'course_slope'.");
  m.def("render", &render_scene, py::arg("scene"), py::arg("width") = 0, py::arg("height") = 0,
        py::arg("threads") = 0,
        "Render a scene (dict or JSON text, as for `wrinkle render`) into an (H, W, 4) RGBA array, "
        "row 0 at the "
        "top: uint8 for the default RGBA8 target, float32 for settings.target = 'float'. "
        "width/height/threads "
        "override the scene's settings when positive. Errors: ValueError naming the JSON path.");
  m.def(
      "read_image", [](const std::string& path) { return image_to_array(read_image(path)); },
      py::arg("path"),
      "read_image(path) -> (H, W, C) float32\n\nA PNG (8/16-bit samples as k/255, k/65535) or EXR "
      "image, row 0 at "
      "the top (display order; wrinkle's t = 0 is the bottom row). ValueError names a bad file.");
  m.def(
      "write_image",
      [](const std::string& path, py::handle image, int bits) {
        const Image img = array_to_image(image);
        if (path.size() >= 4 && path.substr(path.size() - 4) == ".png")
          write_png(path, img, bits);
        else
          write_image(path, img);
      },
      py::arg("path"), py::arg("image"), py::arg("bits") = 8,
      "write_image(path, image, bits=8)\n\nWrites an (H, W[, C]) array (row 0 at the top) as PNG "
      "(8 or 16 bits, "
      "values clamped to [0, 1]) or EXR (32-bit float), atomically.");
  m.def("bake", &bake, py::arg("surface"), py::arg("bump"), py::arg("size") = 256,
        py::arg("method") = "first-order", py::arg("convention") = "opengl",
        "bake(surface, bump, size=256, method='first-order', convention='opengl') -> (size, size, "
        "3) float32\n\n"
        "The tangent-space normal map (rgb = 0.5 n' + 0.5 in the frame T = normalize(p_u), B = n x "
        "T), row 0 at "
        "the top; the same values `wrinkle bake` quantizes.");
  m.def(
      "sample_texture", &sample_texture, py::arg("image"), py::arg("s"), py::arg("t"),
      py::arg("wrap") = "repeat", py::arg("filter") = "bilinear", py::arg("lod") = 0.0,
      "sample_texture(image, s, t, wrap='repeat', filter='bilinear', lod=0.0) -> (n, 4) float64\n\n"
      "OpenGL texture lookups in an (H, W[, C]) image (row 0 at the top, so t = 0 is its last "
      "row): texel "
      "centers at (i + 0.5)/W, wrap 'repeat' | 'clamp-to-edge' | 'mirrored-repeat', filter "
      "'nearest' | "
      "'bilinear' | 'trilinear' over the box-filtered mip chain at level `lod`. Missing channels "
      "read (0, 0, 0, 1).");
  m.attr("__version__") = wrinkle::version();
}
