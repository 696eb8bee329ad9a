// What the areas of the Python module share: spec handles, array conversion (numpy ↔ spans,
// images in display order), and each area's bind function. The module's conventions are in
// module.cpp.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <exception>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "wrinkle/wrinkle.hpp"

namespace wrinkle::python {

namespace py = pybind11;

// --- specs (convert.cpp) ------------------------------------------------------------------

struct SurfaceHandle {
  SurfaceSet set;
  std::string spec;
};
struct BumpHandle {
  DisplacementPtr ptr;
  std::string spec;
};

/// A spec (dict, JSON text, or Surface / Bump) as JSON text; `root` names it in errors.
std::string spec_text(py::handle spec, const std::string& root);
SurfaceHandle make_surface_handle(py::handle spec);
BumpHandle make_bump_handle(py::handle spec);

// --- arrays (convert.cpp) -----------------------------------------------------------------

using DArray = py::array_t<double, py::array::c_style>;
struct UV {
  DArray u, v;
  std::span<const double> su, sv;
  std::size_t n;
};

py::array converted(py::handle obj, const char* name);
DArray as_1d(py::handle obj, const char* name);
void check_finite(std::span<const double> x, const char* name);
/// u and v as spans; with `check`, every value finite (ValueError naming the first that is not).
/// Without it, the caller's library call checks them (in parallel, without the GIL) and
/// rethrow_named names the value as the check here would.
UV as_uv(py::handle u, py::handle v, const char* u_name = "u", const char* v_name = "v",
         bool check = true);
/// Raises the ValueError check_finite gives for uv, if a value is not finite; otherwise
/// rethrows `error` (the library's, caught by the caller outside its GIL release).
[[noreturn]] void rethrow_named(const UV& uv, std::exception_ptr error);
std::vector<int> as_faces(const SurfaceSet& s, py::handle face, std::size_t n);
py::array_t<double> vec3_array(std::size_t n);
std::span<Vec3> as_vec3(py::array_t<double>& a);
NormalMethod method_from(const std::string& name);

// --- threads (convert.cpp) ------------------------------------------------------------------

/// The `threads=` argument of every array function: 0 for WRINKLE_THREADS, else all cores; the
/// library refuses a count outside 0 … 4096 (a ValueError).
BatchSettings batch(int threads);
/// fn(i) for every i in [0, n) on batch(threads).threads threads, in fixed blocks; fn must not
/// throw and each result may depend on its i alone, so the output is the same at any count.
void for_each_index(std::size_t n, int threads, const std::function<void(std::size_t)>& fn);

/// The enum value named `value` in `table`; ValueError "wrap: unknown value 'x' (a, b or c)".
template <class E, std::size_t N>
E enum_argument(const char* argument, const NameTable<E, N>& table, const std::string& value) {
  if (const std::optional<E> e = table.find(value)) return *e;
  throw py::value_error(std::string(argument) + ": unknown value '" + value + "' (" + table.list() +
                        ")");
}

// --- images (convert.cpp; numpy arrays in display order: row 0 is the top row) -------------

py::array_t<float> image_to_array(const Image& img);
Image array_to_image(py::handle obj);

// --- the areas: each defines its functions on the module ------------------------------------

void bind_geometry(py::module_& m);  // geometry.cpp: surfaces, bumps, normals, frames, accuracy
void bind_images(py::module_& m);    // images.cpp: image files, textures, baking, compositing
void bind_render(py::module_& m);    // render.cpp: scenes
void bind_assets(py::module_& m);    // assets.cpp: glTF export, engine loss

}  // namespace wrinkle::python
