// Rasterization (rules in include/wrinkle/raster/rasterizer.hpp; the pieces in
// src/raster/detail/raster_core.hpp are shared with the tiled renderer).
#include "wrinkle/raster/rasterizer.hpp"

#include <stdexcept>
#include <string>

#include "detail/raster_core.hpp"
#include "wrinkle/core/error.hpp"

namespace wrinkle::raster {

std::vector<Vec2> sample_positions(int samples) {
  if (samples != 1 && samples != 2 && samples != 4 && samples != 8)
    throw ArgumentError("sample positions: samples must be 1, 2, 4 or 8, got " +
                        std::to_string(samples));
  const SamplePattern& sp = sample_pattern(samples);
  std::vector<Vec2> out;
  for (int k = 0; k < sp.count; ++k)
    out.emplace_back(sp.x[k] / static_cast<double>(kSub), sp.y[k] / static_cast<double>(kSub));
  return out;
}

void rasterize_triangle(const Vec4 (&clip)[3], const RasterOptions& o,
                        const std::function<void(const Fragment&)>& emit) {
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
    throw ArgumentError("rasterize: viewport must be 1 … 16384 pixels a side");
  (void)sample_positions(o.samples);  // checks the count
  const SamplePattern& sp = sample_pattern(o.samples);
  raster::ClipVertex poly[raster::kMaxClipped];
  const int n = raster::clip_triangle(clip, poly, o.clip_plane ? &*o.clip_plane : nullptr);
  raster::WinVertex win[raster::kMaxClipped];
  for (int i = 0; i < n; ++i) win[i] = raster::to_window(poly[i].p, o.width, o.height);
  for (int i = 1; i + 1 < n; ++i) {  // fan of the clipped polygon
    const int idx[3] = {0, i, i + 1};
    const raster::WinVertex w3[3] = {win[0], win[i], win[i + 1]};
    raster::Setup s;
    if (!raster::setup(w3, o.cull_back, o.width, o.height, s, o.samples > 1)) continue;
    const auto fragment = [&](int x, int y, unsigned mask) {
      const double cx = x + 0.5, cy = y + 0.5;
      // Coverage was decided on the snapped grid; the weights come from the exact window
      // coordinates, so that interpolated points land on the pixel center's ray.
      const Vec3 b = raster::perspective_weights(s, cx, cy);
      Fragment f;
      f.x = x, f.y = y, f.front = s.front, f.mask = mask;
      f.depth = raster::depth_at(s, cx, cy);
      f.bary = b[0] * poly[idx[0]].bary + b[1] * poly[idx[1]].bary + b[2] * poly[idx[2]].bary;
      emit(f);
    };
    // Each sample count (1, 2, 4 or 8: checked above) by the scan the renderer draws it with.
    const int X = o.width - 1, Y = o.height - 1;
    switch (o.samples) {
      case 1:
        raster::scan(s, 0, 0, X, Y, [&](int x, int y) { fragment(x, y, 1u); });
        break;
      case 2:
        raster::scan_samples<2>(s, sp, 0, 0, X, Y, fragment);
        break;
      case 4:
        raster::scan_samples<4>(s, sp, 0, 0, X, Y, fragment);
        break;
      default:
        raster::scan_samples<8>(s, sp, 0, 0, X, Y, fragment);
    }
  }
}

}  // namespace wrinkle::raster
