// One tile: visibility of the opaque objects by exact edge functions and the depth test, their
// shading batched per object, the background, then the translucent objects.
#include <algorithm>
#include <limits>

#include "detail/pipeline.hpp"

namespace wrinkle::detail::pipeline {

void Renderer::tile(int t, Framebuffer& fb) {
  const int tx = t % tiles_x_, ty = t / tiles_x_;
  const int x0 = tx * kTile, y0 = ty * kTile;
  const int x1 = std::min(st_.width, x0 + kTile) - 1, y1 = std::min(st_.height, y0 + kTile) - 1;
  const std::size_t npix =
      static_cast<std::size_t>(x1 - x0 + 1) * static_cast<std::size_t>(y1 - y0 + 1);
  thread_local std::vector<double> depth;
  thread_local std::vector<const Tri*> id;
  thread_local std::vector<Frag> frags;
  thread_local std::vector<Eigen::Vector4d> colors;
  depth.assign(npix, std::numeric_limits<double>::infinity());
  id.assign(npix, nullptr);
  const TileView view{x0, y0, x1, y1, depth, frags, colors};
  // Visibility of the opaque objects, in submission order.
  for (const Chunk& c : chunks_) {
    if (objects_[static_cast<std::size_t>(c.object)].translucent) continue;
    for (std::uint32_t k = c.bin_offset[static_cast<std::size_t>(t)];
         k < c.bin_offset[static_cast<std::size_t>(t) + 1]; ++k) {
      const Tri& tr = c.tris[c.bin_items[k]];
      raster::scan(tr.s, x0, y0, x1, y1, [&](int x, int y) {
        const double z = raster::depth_at(tr.s, x + 0.5, y + 0.5);
        const std::size_t p = view.local(x, y);
        if (z < depth[p]) depth[p] = z, id[p] = &tr;
      });
    }
  }
  // Shading, batched per object.
  long long shaded = 0;
  for (std::size_t oi = 0; oi < objects_.size(); ++oi) {
    frags.clear();
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Tri* tr = id[view.local(x, y)];
        if (tr && tr->object == static_cast<int>(oi))
          frags.push_back({x, y, tr, depth[view.local(x, y)]});
      }
    if (frags.empty()) continue;
    shade(objects_[oi], frags, colors);
    for (std::size_t k = 0; k < frags.size(); ++k) {
      Eigen::Vector4d c = colors[k];
      c[3] = 1;  // opaque
      store(fb, pixel(frags[k].x, frags[k].y), c);
    }
    shaded += static_cast<long long>(frags.size());
  }
  const bool env_bg = st_.background_environment && world_.environment;
  const Rgba8 clear8 = to_rgba8(fb, st_.clear);  // encoded on an sRGB target, as GL does
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (id[view.local(x, y)]) continue;
      const std::size_t p = pixel(x, y);
      if (env_bg)
        store(fb, p, background(x, y));
      else if (fb.target == RenderTarget::rgba8)
        std::copy(clear8.begin(), clear8.end(), &fb.rgba8[4 * p]);
      else
        for (std::size_t k = 0; k < 4; ++k)
          fb.rgbaf[4 * p + k] = static_cast<float>(st_.clear[static_cast<Eigen::Index>(k)]);
    }
  shaded += draw_translucent(t, view, fb);
  if (stats_) {
#pragma omp atomic
    stats_->fragments_shaded += shaded;
  }
}

}  // namespace wrinkle::detail::pipeline
