// Normal-map decoding: bytes → a small RGB image → decode_normal at every texel and the
// normal-map displacement on a plane: unit normals, finite gradients.
#include <cstdint>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const int w = 1 + data[0] % 8, h = 1 + data[1] % 8;
  const bool dx = data[2] & 1;
  const std::size_t need = static_cast<std::size_t>(w * h * 3);
  wrinkle::Image img(w, h, 3);
  for (std::size_t k = 0; k < need; ++k)
    img.data()[k] = (3 + k < size ? data[3 + k] : 128) / 255.0f;
  const auto conv =
      dx ? wrinkle::NormalMapConvention::directx : wrinkle::NormalMapConvention::opengl;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const wrinkle::Vec3 n = wrinkle::decode_normal(img.texel(x, y), conv);
      wrinkle::fuzz::require(n.allFinite() && std::abs(n.norm() - 1) < 1e-9, "decoded normal unit");
    }
  static const wrinkle::SurfacePtr plane = wrinkle::make_surface(R"({"type":"plane"})");
  const wrinkle::NormalMapDisplacement d(img, conv, wrinkle::Wrap::repeat, plane);
  for (double u : {0.0, 0.37, 1.0}) {
    const wrinkle::BumpSample s = d.eval(u, 1 - u);
    wrinkle::fuzz::require(std::isfinite(s.d_u) && std::isfinite(s.d_v),
                           "normal-map gradient finite");
    const wrinkle::Vec3 n =
        wrinkle::displaced_normal(*plane, d, u, 1 - u, wrinkle::NormalMethod::surface_gradient);
    wrinkle::fuzz::require(n.allFinite() && std::abs(n.norm() - 1) < 1e-9,
                           "normal-map normal unit");
  }
  return 0;
}
