// Images for the Python module: reading and writing files, OpenGL texture sampling, normal-map
// baking, and image compositing (raster/blend).
#include <cmath>

#include "common.hpp"

namespace wrinkle::python {

namespace {

py::array_t<float> bake(py::handle surface, py::handle bump, int size, const std::string& method,
                        const std::string& convention, int threads) {
  const SurfaceHandle s = make_surface_handle(surface);
  const BumpHandle b = make_bump_handle(bump);
  if (s.set.face_count() != 1)
    throw py::value_error("bake: normal maps are baked over a one-face surface");
  if (size < 1 || size > kMaxImageSide) throw py::value_error("size: must be from 1 to 16384");
  const NormalMapConvention c = enum_argument("convention", kNormalMapConventionNames, convention);
  BakeOptions o;
  o.width = o.height = size;
  o.method = method_from(method);
  o.convention = c;
  o.threads = batch(threads).threads;
  Image img;
  {
    py::gil_scoped_release release;
    img = bake_normal_map(s.set.face(0), s.set.bump_for_face(b.ptr, 0), o);
  }
  return image_to_array(img);
}

py::array_t<double> sample_texture(py::handle image, py::handle s, py::handle t,
                                   const std::string& wrap, const std::string& filter, double lod,
                                   int threads) {
  const Texture tex(array_to_image(image));
  const UV st = as_uv(s, t, "s", "t");
  if (!std::isfinite(lod)) throw py::value_error("lod: must be a finite number");
  SamplerOptions o;
  o.wrap_s = o.wrap_t = enum_argument("wrap", kWrapNames, wrap);
  o.filter = enum_argument("filter", kFilterNames, filter);
  thread_count(threads);  // refuses a count outside 0 … 4096 before the GIL is released
  py::array_t<double> out({static_cast<py::ssize_t>(st.n), py::ssize_t{4}});
  double* p = out.mutable_data();
  {
    py::gil_scoped_release release;
    for_each_index(st.n, threads, [&](std::size_t i) {
      const Eigen::Vector4d v = tex.sample(st.su[i], st.sv[i], o, lod);
      for (int c = 0; c < 4; ++c) p[4 * i + static_cast<std::size_t>(c)] = v[c];
    });
  }
  return out;
}

// Runs parse(text, state), naming the argument in its error.
template <class Parse>
void parse_argument(const char* name, const std::string& text, BlendState& state, Parse parse) {
  try {
    parse(text, state);
  } catch (const ArgumentError& e) {
    throw ArgumentError(std::string(name) + ": " + e.what());
  }
}

py::array_t<float> composite_arrays(py::handle src, py::handle dst, const std::string& func,
                                    const std::string& equation, py::handle constant,
                                    bool eight_bit, int threads) {
  BlendState st;
  parse_argument("func", func, st, parse_blend_func);
  parse_argument("equation", equation, st, parse_blend_equations);
  if (!constant.is_none()) {
    const DArray c = as_1d(constant, "constant");
    if (c.size() != 4) throw py::value_error("constant: expected four numbers (r, g, b, a)");
    check_finite(std::span<const double>(c.data(), 4), "constant");
    st.constant = Eigen::Vector4d(c.data()[0], c.data()[1], c.data()[2], c.data()[3]);
  }
  const Image s = array_to_image(src), d = array_to_image(dst);
  const BatchSettings settings = batch(threads);
  Image out;
  {
    py::gil_scoped_release release;
    out = composite(s, d, st, eight_bit, "src", "dst", settings);
  }
  return image_to_array(out);
}

py::array_t<float> average_arrays(const py::sequence& arrays, bool eight_bit, int threads) {
  std::vector<Image> images;
  for (const py::handle a : arrays) images.push_back(array_to_image(a));
  const BatchSettings settings = batch(threads);
  Image out;
  {
    py::gil_scoped_release release;
    out = average(images, eight_bit, {}, settings);
  }
  return image_to_array(out);
}

}  // namespace

void bind_images(py::module_& m) {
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
        py::arg("method") = "first-order", py::arg("convention") = "opengl", py::arg("threads") = 0,
        "bake(surface, bump, size=256, method='first-order', convention='opengl', threads=0) -> "
        "(size, size, 3) float32\n\n"
        "The tangent-space normal map (rgb = 0.5 n' + 0.5 in the frame T = normalize(p_u), B = n x "
        "T), row 0 at "
        "the top; the same values `wrinkle bake` quantizes.");
  m.def("sample_texture", &sample_texture, py::arg("image"), py::arg("s"), py::arg("t"),
        py::arg("wrap") = "repeat", py::arg("filter") = "bilinear", py::arg("lod") = 0.0,
        py::arg("threads") = 0,
        "sample_texture(image, s, t, wrap='repeat', filter='bilinear', lod=0.0, threads=0) -> (n, "
        "4) float64\n\n"
        "OpenGL texture lookups in an (H, W[, C]) image (row 0 at the top, so t = 0 is its last "
        "row): texel "
        "centers at (i + 0.5)/W, wrap 'repeat' | 'clamp-to-edge' | 'mirrored-repeat', filter "
        "'nearest' | "
        "'bilinear' | 'trilinear' over the box-filtered mip chain at level `lod`. Missing channels "
        "read (0, 0, 0, 1).");
  m.def("composite", &composite_arrays, py::arg("src"), py::arg("dst"), py::arg("func"),
        py::arg("equation") = "ADD", py::arg("constant") = py::none(), py::arg("eight_bit") = false,
        py::arg("threads") = 0,
        "composite(src, dst, func, equation='ADD', constant=None, eight_bit=False, threads=0) -> "
        "(H, W, 4) float32\n\n"
        "Blends two equal-sized (H, W[, C]) images with one OpenGL blend state, as `wrinkle "
        "composite`: func 'SRC,DST[,SRC_ALPHA,DST_ALPHA]' and equation 'EQ[,EQ_ALPHA]' in GL names "
        "without GL_, constant (r, g, b, a) for glBlendColor. eight_bit: quantize to 8 bits and "
        "use GL's 8-bit arithmetic (bit-exact with an RGBA8 framebuffer); else the float formula.");
  m.def("average", &average_arrays, py::arg("images"), py::arg("eight_bit") = false,
        py::arg("threads") = 0,
        "average(images, eight_bit=False, threads=0) -> (H, W, 4) float32\n\n"
        "The mean of two or more equal-sized images, each weighted 1/n, as `wrinkle average` "
        "(glBlendFunc(CONSTANT_ALPHA, ONE) with constant alpha 1/n; eight_bit: GL's 8-bit "
        "arithmetic).");
}

}  // namespace wrinkle::python
