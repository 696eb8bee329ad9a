// Translucency and blending: translucent objects drawn after the opaque ones, blended by
// raster/blend.hpp (blend8 for RGBA8 targets, bit-exact with Mesa; blend for float targets).
#include "detail/pipeline.hpp"
#include "wrinkle/raster/blend.hpp"

namespace wrinkle::detail::pipeline {

// The translucent objects over the tile's opaque image, in translucent_order_ (back to front
// when sorted), each fragment in front of the opaque depth blended by the object's BlendState
// (default: src_alpha, one_minus_src_alpha). Returns the fragments shaded.
template <int S>
long long Renderer::draw_translucent(int t, const TileView& v, const Framebuffer& fb) {
  const int x0 = v.x0, y0 = v.y0, x1 = v.x1, y1 = v.y1;
  const raster::SamplePattern& sp = v.pattern;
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
        const SampleDepths<S> sd(tr.s, sp);
        cover<S>(tr.s, sp, x0, y0, x1, y1, [&](int x, int y, unsigned mask) {
          const std::size_t p = v.sample(x, y, 0);
          unsigned passed = 0;
          double z[S];
          sd.at(x, y, z);
          for (int j = 0; j < S; ++j) {
            if (!(mask >> j & 1)) continue;
            double& d = depth[p + static_cast<std::size_t>(j)];
            if (!(z[j] < d)) continue;
            if (m.depth_write) d = z[j];
            passed |= 1u << j;
          }
          if (passed) frags.push_back({x, y, &tr, passed});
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
    // Each fragment blends into the samples it covers, in drawing order.
    for (std::size_t k = 0; k < frags.size(); ++k) {
      const std::size_t p0 = v.sample(frags[k].x, frags[k].y, 0);
      const Rgba8 src = {unorm8(colors[k][0]), unorm8(colors[k][1]), unorm8(colors[k][2]),
                         unorm8(colors[k][3])};
      for (int j = 0; j < S; ++j) {
        if (!(frags[k].mask >> j & 1)) continue;
        const std::size_t p = p0 + static_cast<std::size_t>(j);
        if (fb.target == RenderTarget::rgba8 && fb.srgb) {
          // GL_FRAMEBUFFER_SRGB: the destination decoded, blended in linear, the result encoded.
          const std::uint8_t* d = &v.color8[4 * p];
          const Eigen::Vector4d dst(srgb_decode8(d[0]), srgb_decode8(d[1]), srgb_decode8(d[2]),
                                    d[3] / 255.0);
          const Rgba8 r = to_rgba8(fb, blend(bs, colors[k], dst));
          std::copy(r.begin(), r.end(), &v.color8[4 * p]);
        } else if (fb.target == RenderTarget::rgba8) {
          const Rgba8 dst = {v.color8[4 * p], v.color8[4 * p + 1], v.color8[4 * p + 2],
                             v.color8[4 * p + 3]};
          const Rgba8 r = blend8(bs, src, dst);
          std::copy(r.begin(), r.end(), &v.color8[4 * p]);
        } else {
          float* d = &v.colorf[4 * p];
          const Eigen::Vector4d r = blend(bs, colors[k], Eigen::Vector4d(d[0], d[1], d[2], d[3]));
          for (int c = 0; c < 4; ++c) d[c] = static_cast<float>(r[c]);
        }
      }
    }
    shaded += static_cast<long long>(frags.size());
  }
  return shaded;
}

template long long Renderer::draw_translucent<1>(int, const TileView&, const Framebuffer&);
template long long Renderer::draw_translucent<2>(int, const TileView&, const Framebuffer&);
template long long Renderer::draw_translucent<4>(int, const TileView&, const Framebuffer&);
template long long Renderer::draw_translucent<8>(int, const TileView&, const Framebuffer&);

}  // namespace wrinkle::detail::pipeline
