// wrinkle.render: scenes (dicts or JSON text, as for `wrinkle render`) to numpy images.
#include <cstring>

#include "common.hpp"

namespace wrinkle::python {

namespace {

// wrinkle.render(scene) → (H, W, 4) uint8 (RGBA8 target, the default) or float32 ("target":
// "float"), row 0 at the top (as images are shown).
py::array render_scene(py::handle spec, int width, int height, int threads) {
  Scene scene = make_scene(spec_text(spec, "scene"));
  if (width > 0) scene.settings.width = width;
  if (height > 0) scene.settings.height = height;
  if (threads > 0) scene.settings.threads = threads;
  const World& world = scene.world;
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

}  // namespace

void bind_render(py::module_& m) {
  m.def("render", &render_scene, py::arg("scene"), py::arg("width") = 0, py::arg("height") = 0,
        py::arg("threads") = 0,
        "Render a scene (dict or JSON text, as for `wrinkle render`) into an (H, W, 4) RGBA array, "
        "row 0 at the "
        "top: uint8 for the default RGBA8 target, float32 for settings.target = 'float'. "
        "width/height/threads "
        "override the scene's settings when positive. Errors: ValueError naming the JSON path.");
}

}  // namespace wrinkle::python
