// wrinkle.surface, wrinkle.bump and the functions over them: normals, points, samples, frames,
// bump samples, the error bound, angles, the accuracy study.
#include <cmath>

#include "common.hpp"

namespace wrinkle::python {

namespace {

// --- functions ---------------------------------------------------------------------------

// displace_batch into a new (n, 3) array: the normals by `method`, or the points.
py::array_t<double> displace(py::handle surface, py::handle bump, py::handle u, py::handle v,
                             py::handle face, NormalMethod method, bool points, int threads) {
  const SurfaceHandle s = make_surface_handle(surface);
  const BumpHandle b = make_bump_handle(bump);
  // The library checks u and v on all threads (a serial check here was 5 ms of a 4 M-point call
  // that takes 35 on two threads); a value it refuses is named here as Python names it.
  const UV uv = as_uv(u, v, "u", "v", false);
  const std::vector<int> faces = as_faces(s.set, face, uv.n);
  py::array_t<double> out = vec3_array(uv.n);
  const std::span<Vec3> o = as_vec3(out);
  std::exception_ptr refused;
  {
    py::gil_scoped_release release;
    try {
      displace_batch(s.set, b.ptr, faces, uv.su, uv.sv, method, points ? o : std::span<Vec3>{},
                     points ? std::span<Vec3>{} : o, PointMode::displaced, batch(threads));
    } catch (const ArgumentError&) {
      refused = std::current_exception();
    }
  }
  if (refused) rethrow_named(uv, refused);
  return out;
}

py::array_t<double> normals(py::handle surface, py::handle bump, py::handle u, py::handle v,
                            const std::string& method, py::handle face, int threads) {
  return displace(surface, bump, u, v, face, method_from(method), false, threads);
}

py::array_t<double> displaced_points(py::handle surface, py::handle bump, py::handle u,
                                     py::handle v, py::handle face, int threads) {
  return displace(surface, bump, u, v, face, NormalMethod::exact, true, threads);
}

// Per-point evaluation on the right face, on `threads` threads (one batch call for one-face
// surfaces).
template <class Fn>
void for_points(const SurfaceSet& s, const std::vector<int>& faces, const UV& uv, int threads,
                Fn fn) {
  for_each_index(uv.n, threads,
                 [&](std::size_t i) { fn(i, s.face(faces.empty() ? 0 : faces[i])); });
}

py::dict sample(py::handle surface, py::handle u, py::handle v, py::handle face, int threads) {
  const SurfaceHandle s = make_surface_handle(surface);
  const UV uv = as_uv(u, v);
  const std::vector<int> faces = as_faces(s.set, face, uv.n);
  std::vector<SurfaceSample> samples(uv.n);
  {
    py::gil_scoped_release release;
    if (faces.empty())
      s.set.faces[0]->eval_batch(uv.su, uv.sv, samples, batch(threads));
    else
      for_points(s.set, faces, uv, threads,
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

py::dict frame(py::handle surface, py::handle u, py::handle v, py::handle face, int threads) {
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
    for_points(s.set, faces, uv, threads, [&](std::size_t i, const Surface& surf) {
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

py::dict bump_sample(py::handle bump, py::handle u, py::handle v, int threads) {
  const BumpHandle b = make_bump_handle(bump);
  const UV uv = as_uv(u, v);
  std::vector<BumpSample> samples(uv.n);
  {
    py::gil_scoped_release release;
    b.ptr->eval_batch(uv.su, uv.sv, samples, batch(threads));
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
                                py::handle face, int threads) {
  const SurfaceHandle s = make_surface_handle(surface);
  const BumpHandle b = make_bump_handle(bump);
  const UV uv = as_uv(u, v, "u", "v", false);  // checked by the library, as in displace()
  const std::vector<int> faces = as_faces(s.set, face, uv.n);
  py::array_t<double> out(static_cast<py::ssize_t>(uv.n));
  const std::span<double> o(out.mutable_data(), uv.n);
  std::exception_ptr refused;
  {
    py::gil_scoped_release release;
    try {
      first_order_error_bound_batch(s.set, b.ptr, faces, uv.su, uv.sv, o, batch(threads));
    } catch (const ArgumentError&) {
      refused = std::current_exception();
    }
  }
  if (refused) rethrow_named(uv, refused);
  return out;
}

// (n, 3) float64 view, zero-copy when contiguous.
DArray as_n3(py::handle obj, const char* name) {
  if (py::isinstance<py::array>(obj) &&
      !py::reinterpret_borrow<py::array>(obj).dtype().equal(py::dtype::of<double>()))
    throw py::value_error(std::string(name) + ": expected a float64 array");
  const DArray a =
      DArray::ensure(py::isinstance<py::array>(obj) ? py::reinterpret_borrow<py::array>(obj)
                                                    : converted(obj, name));
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(name) + ": expected shape (n, 3)");
  return a;
}

py::array_t<double> angle_between_arrays(py::handle a, py::handle b, int threads) {
  const DArray x = as_n3(a, "a"), y = as_n3(b, "b");
  if (x.shape(0) != y.shape(0)) throw py::value_error("a and b must have the same number of rows");
  const std::size_t n = static_cast<std::size_t>(x.shape(0));
  check_finite({x.data(), 3 * n}, "a (flattened)");
  check_finite({y.data(), 3 * n}, "b (flattened)");
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  const Vec3* px = reinterpret_cast<const Vec3*>(x.data());
  const Vec3* py_ = reinterpret_cast<const Vec3*>(y.data());
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for_each_index(n, threads,
                   [&](std::size_t i) { o[i] = wrinkle::angle_between(px[i], py_[i]); });
  }
  return out;
}

py::dict accuracy(py::handle surface, py::handle bump, int grid, int threads) {
  const SurfaceHandle s = make_surface_handle(surface);
  const BumpHandle b = make_bump_handle(bump);
  AccuracyReport r;
  {
    py::gil_scoped_release release;
    r = accuracy_study(s.set, b.ptr, grid, batch(threads));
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

}  // namespace

void bind_geometry(py::module_& m) {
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
        py::arg("method") = "exact", py::arg("face") = py::none(), py::arg("threads") = 0,
        "normals(surface, bump, u, v, method='exact', face=None, threads=0) -> (n, 3) float64\n\n"
        "Unit normals of the displaced surface p + d n at (u[i], v[i]). method: 'exact',\n"
        "'first-order' (Blinn), 'surface-gradient' (Mikkelsen), 'finite-difference' (oracle),\n"
        "'none' (the undisplaced n) or 'course-printed' (the course's wrong-signed formula).\n"
        "face: (n,) integer ptex face indices, required for subdivision surfaces.\n"
        "Identical, bit for bit, to `wrinkle eval` on the same inputs.");
  m.def("displaced_points", &displaced_points, py::arg("surface"), py::arg("bump"), py::arg("u"),
        py::arg("v"), py::arg("face") = py::none(), py::arg("threads") = 0,
        "displaced_points(surface, bump, u, v, face=None, threads=0) -> (n, 3) float64\n\nThe "
        "points p + d n, "
        "model units.");
  m.def("sample", &sample, py::arg("surface"), py::arg("u"), py::arg("v"),
        py::arg("face") = py::none(), py::arg("threads") = 0,
        "sample(surface, u, v, face=None, threads=0) -> dict\n\n"
        "'p', 'p_u', 'p_v', 'p_uu', 'p_uv', 'p_vv': (n, 3) float64, the surface and its exact\n"
        "first and second partial derivatives.");
  m.def("frame", &frame, py::arg("surface"), py::arg("u"), py::arg("v"),
        py::arg("face") = py::none(), py::arg("threads") = 0,
        "frame(surface, u, v, face=None, threads=0) -> dict\n\n"
        "'n', 'n_u', 'n_v': (n, 3) unit normal and its Weingarten derivatives; 'J': (n,) area\n"
        "element |p_u x p_v|; 'K', 'H': (n,) Gaussian and mean curvature (H < 0 for outward\n"
        "convex); 'degenerate': (n,) bool, True where J = 0 (fields are interior limits).");
  m.def("bump_sample", &bump_sample, py::arg("bump"), py::arg("u"), py::arg("v"),
        py::arg("threads") = 0,
        "bump_sample(bump, u, v, threads=0) -> dict\n\n'd', 'd_u', 'd_v': (n,) float64, the "
        "displacement and "
        "its derivatives.");
  m.def("first_order_error_bound", &error_bound, py::arg("surface"), py::arg("bump"), py::arg("u"),
        py::arg("v"), py::arg("face") = py::none(), py::arg("threads") = 0,
        "first_order_error_bound(surface, bump, u, v, face=None, threads=0) -> (n,) float64\n\n"
        "An upper bound, in radians, on the angle between the first-order and exact normals.");
  m.def("angle_between", &angle_between_arrays, py::arg("a"), py::arg("b"), py::arg("threads") = 0,
        "angle_between(a, b, threads=0) -> (n,) float64\n\nAngles in radians between rows of two "
        "(n, 3) arrays, "
        "atan2(|a x b|, a.b): accurate at every angle (acos is not).");
  m.def(
      "accuracy", &accuracy, py::arg("surface"), py::arg("bump"), py::arg("grid") = 64,
      py::arg("threads") = 0,
      "accuracy(surface, bump, grid=64, threads=0) -> dict\n\n"
      "The `wrinkle accuracy` study: max/median angles over a grid x grid of cell centers\n"
      "('first_order_error', 'error_bound', 'perturbation', 'course_error'), 'bound_violations',\n"
      "'max_bound_ratio', and the convergence study 'eps', 'eps_error', 'eps_course' with the\n"
      "fitted log-log 'slope' and 'course_slope'.");
}

}  // namespace wrinkle::python
