// Translucency and blending: translucent objects drawn after the opaque ones, blended by
// raster/blend.hpp (blend8 for RGBA8 targets, bit-exact with Mesa; blend for float targets).
#include "detail/pipeline.hpp"
#include "wrinkle/raster/blend.hpp"

namespace wrinkle::detail::pipeline {

// The translucent objects over the tile's opaque image, in translucent_order_ (back to front
// when sorted), each fragment in front of the opaque depth blended by the object's BlendState
// (default: src_alpha, one_minus_src_alpha). Returns the fragments shaded.
long long Renderer::draw_translucent(int t, const TileView& v, Framebuffer& fb) {
  const int x0 = v.x0, y0 = v.y0, x1 = v.x1, y1 = v.y1;
  std::vector<double>& depth = v.depth;
  std::vector<Frag>& frags = v.frags;
  std::vector<Eigen::Vector4d>& colors = v.colors;
  long long shaded = 0;
  // Translucent objects, back to front, blended.
  for (int oi : translucent_order_) {
    const Prepared& P = objects_[static_cast<std::size_t>(oi)];
    const Material& m = P.ob->material;
    frags.clear();
    for (int ci : object_chunks_[static_cast<std::size_t>(oi)]) {
      const Chunk& c = chunks_[static_cast<std::size_t>(ci)];
      for (std::uint32_t k = c.bin_offset[static_cast<std::size_t>(t)];
           k < c.bin_offset[static_cast<std::size_t>(t) + 1]; ++k) {
        const Tri& tr = c.tris[c.bin_items[k]];
        raster::scan(tr.s, x0, y0, x1, y1, [&](int x, int y) {
          const double z = raster::depth_at(tr.s, x + 0.5, y + 0.5);
          const std::size_t p = v.local(x, y);
          if (!(z < depth[p])) return;
          if (m.depth_write) depth[p] = z;
          frags.push_back({x, y, &tr, z});
        });
      }
    }
    if (frags.empty()) continue;
    shade(P, frags, colors);
    BlendState bs;
    if (m.blend) {
      bs = *m.blend;
    } else {
      bs.src_rgb = bs.src_alpha = BlendFactor::src_alpha;
      bs.dst_rgb = bs.dst_alpha = BlendFactor::one_minus_src_alpha;
    }
    for (std::size_t k = 0; k < frags.size(); ++k) {
      const std::size_t p = pixel(frags[k].x, frags[k].y);
      if (fb.target == RenderTarget::rgba8 && fb.srgb) {
        // GL_FRAMEBUFFER_SRGB: the destination decoded, blended in linear, the result encoded.
        const std::uint8_t* d = &fb.rgba8[4 * p];
        const Eigen::Vector4d dst(srgb_decode8(d[0]), srgb_decode8(d[1]), srgb_decode8(d[2]),
                                  d[3] / 255.0);
        const Rgba8 r = to_rgba8(fb, blend(bs, colors[k], dst));
        std::copy(r.begin(), r.end(), &fb.rgba8[4 * p]);
      } else if (fb.target == RenderTarget::rgba8) {
        const Rgba8 src = {to_unorm8(colors[k][0]), to_unorm8(colors[k][1]),
                           to_unorm8(colors[k][2]), to_unorm8(colors[k][3])};
        const Rgba8 dst = {fb.rgba8[4 * p], fb.rgba8[4 * p + 1], fb.rgba8[4 * p + 2],
                           fb.rgba8[4 * p + 3]};
        const Rgba8 r = blend8(bs, src, dst);
        for (std::size_t c = 0; c < 4; ++c) fb.rgba8[4 * p + c] = r[c];
      } else {
        const Eigen::Vector4d dst(fb.rgbaf[4 * p], fb.rgbaf[4 * p + 1], fb.rgbaf[4 * p + 2],
                                  fb.rgbaf[4 * p + 3]);
        const Eigen::Vector4d r = blend(bs, colors[k], dst);
        for (std::size_t c = 0; c < 4; ++c)
          fb.rgbaf[4 * p + c] = static_cast<float>(r[static_cast<Eigen::Index>(c)]);
      }
    }
    shaded += static_cast<long long>(frags.size());
  }
  return shaded;
}

}  // namespace wrinkle::detail::pipeline
