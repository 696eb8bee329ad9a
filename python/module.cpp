// The Python module `wrinkle`: the C++ core over numpy arrays.
//
// Inputs u, v are 1-D float64 arrays, used in place when C-contiguous (no copy); other
// sequences are converted once; an ndarray of another dtype or shape is a ValueError.
// Outputs are new numpy arrays that the C++ batch paths fill directly. Specs are dicts with
// the JSON spec's `type` and parameter names (or JSON text, or objects made once by
// wrinkle.surface / wrinkle.bump). SpecError becomes ValueError with the same message.
// The GIL is released while C++ computes.
//
// One file per area: geometry.cpp, images.cpp, render.cpp, assets.cpp; what they share is common.hpp.
#include "common.hpp"

using namespace wrinkle;
using namespace wrinkle::python;

PYBIND11_MODULE(wrinkle, m) {
  m.doc() =
      "wrinkle: exact and first-order normals of bump-mapped surfaces.\n\n"
      "Specs are dicts with a 'type' and the parameters of the JSON specs, e.g.\n"
      "{'type': 'torus', 'major_radius': 1, 'minor_radius': 0.4} and\n"
      "{'type': 'waves', 'amplitude': 0.01, 'fu': 8, 'fv': 8}. u and v are 1-D float64 arrays of\n"
      "parameters (used without copying when contiguous). Angles are in radians, lengths in\n"
      "model units. Bad specs and arrays raise ValueError. Array functions, bake, accuracy,\n"
      "engine_loss, export and render release the GIL and run on threads=N threads (default 0:\n"
      "the WRINKLE_THREADS environment variable, else every core), with the same bits at any\n"
      "count.";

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
  bind_geometry(m);
  bind_images(m);
  bind_render(m);
  bind_assets(m);
  m.attr("__version__") = wrinkle::version();
}
