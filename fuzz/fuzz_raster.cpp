// Geometry: random triangles (NaN, inf, huge, degenerate, behind the eye, across the near
// plane — the bytes are raw doubles, so every bit pattern occurs) through clipping and
// rasterization into a 24 × 16 viewport, with and without culling and a user clip plane:
// never a fragment outside the viewport, barycentrics finite, depth in [0, 1].
#include <cstdint>
#include <cstring>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  double v[16] = {};
  std::memcpy(v, data, std::min(size, sizeof v));
  wrinkle::Vec4 clip[3];
  for (int i = 0; i < 3; ++i)
    clip[i] = wrinkle::Vec4(v[4 * i], v[4 * i + 1], v[4 * i + 2], v[4 * i + 3]);
  wrinkle::RasterOptions o;
  o.width = 24, o.height = 16;
  o.cull_back = size > 0 && (data[0] & 1);
  if (size > 96) o.clip_plane = wrinkle::Vec4(v[12], v[13], v[14], v[15]);
  long count = 0;
  wrinkle::rasterize_triangle(clip, o, [&](const wrinkle::Fragment& f) {
    wrinkle::fuzz::require(f.x >= 0 && f.x < 24 && f.y >= 0 && f.y < 16,
                           "fragment inside the viewport");
    wrinkle::fuzz::require(f.bary.allFinite(), "barycentrics finite");
    wrinkle::fuzz::require(f.depth >= -1e-9 && f.depth <= 1 + 1e-9, "depth in [0, 1]");
    wrinkle::fuzz::require(++count <= 24 * 16 * 10,
                           "at most a few fragments per pixel (clipped fan)");
  });
  return 0;
}
