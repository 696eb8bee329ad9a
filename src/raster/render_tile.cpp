// One tile: visibility of the opaque objects by exact edge functions and the depth test at
// every sample, their shading batched per object (once per pixel per triangle), the background,
// the translucent objects, and the resolve of the samples into the framebuffer.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "detail/pipeline.hpp"

namespace wrinkle::detail::pipeline {

namespace {

// Whether two triangles of the same object are one smooth piece of its surface: pieces of one
// clipped triangle, or triangles of screen areas within 1.25x of each other that share a vertex
// (and, in a grid tessellation, a face; a mesh drawn as it is shares vertices only where it is
// welded, i.e. where its normals and texture coordinates are continuous). Measured on
// bench/scenes/torus_bump.json at 4x against llvmpipe over the pixels 4x changes: 52.8 dB, and
// 774k fragments against 760k at 1x; merging regardless of area 45 dB (767k), not merging 54 dB
// (1.19 M fragments).
// Every test is evaluated and combined without a branch: at 4x, 47 % of the benchmark frame's
// covered pixels lie on an edge (400k), and which pairs join is not predictable.
inline bool smooth_neighbors(const Tri& a, const Tri& b) {
  // Similar screen areas: a neighbor much smaller on screen (grazing, at a silhouette)
  // extrapolates to quite another (u, v) at the pixel center, and GL averages its color in.
  // The ratio of the areas within (1/1.25, 1.25), by products (no division on this path).
  constexpr double kRatio = 1.25;
  const double ia = a.s.inv_area, ib = b.s.inv_area;
  const double x = std::abs(ia), y = std::abs(ib);
  const bool similar = (ia * ib > 0) & (x < kRatio * y) & (x * kRatio > y);
  bool shared = false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) shared |= a.vertex[i] == b.vertex[j];
  return (a.object == b.object) &
         ((a.triangle == b.triangle) | (similar & shared & (a.face == b.face)));
}

// A pixel's n fragments (one per triangle, given as the triangle's id and the samples it won):
// those of smooth neighbors become one, covering all their samples and shaded for the triangle
// that won the most of them. GL shades each triangle at the pixel center, extrapolating its
// attributes; here every fragment evaluates the exact surface, so the fragments of triangles of
// one smooth piece would shade the same point (the center, extrapolated from triangles of
// similar size): one evaluation serves them. Silhouettes, creases between faces, objects and
// unwelded edges keep their own fragments. Returns how many fragments remain, in [0, n).
std::size_t merge_fragments(std::uint32_t* id, unsigned* mask, std::size_t n,
                            const Tri* const* tri_of) {
  // The number of samples of a mask (at most 8 bits; std::popcount is a library call without
  // POPCNT, which the portable build does not assume).
  const auto bits = [](unsigned m) {
    m = m - ((m >> 1) & 0x55u);
    m = (m & 0x33u) + ((m >> 2) & 0x33u);
    return (m + (m >> 4)) & 0x0Fu;
  };
  if (n == 2) {  // most edge pixels: two triangles, one merged fragment or both kept
    const bool join = smooth_neighbors(*tri_of[id[0]], *tri_of[id[1]]);
    id[0] = (join && bits(mask[1]) > bits(mask[0])) ? id[1] : id[0];
    mask[0] |= join ? mask[1] : 0u;
    return join ? 1 : 2;
  }
  for (std::size_t j = 1; j < n;) {
    std::size_t i = 0;
    while (i < j && !smooth_neighbors(*tri_of[id[i]], *tri_of[id[j]])) ++i;
    if (i == j) {
      ++j;
      continue;
    }
    if (bits(mask[j]) > bits(mask[i])) id[i] = id[j];
    mask[i] |= mask[j];
    std::copy(id + j + 1, id + n, id + j);
    std::copy(mask + j + 1, mask + n, mask + j);
    --n;
  }
  return n;
}

}  // namespace

void Renderer::tile(int t, Framebuffer& fb) {
  switch (st_.samples) {
    case 2:
      return tile_samples<2>(t, fb);
    case 4:
      return tile_samples<4>(t, fb);
    case 8:
      return tile_samples<8>(t, fb);
    default:
      return tile_samples<1>(t, fb);
  }
}

template <int S>
void Renderer::tile_samples(int t, Framebuffer& fb) {
  const int tx = t % tiles_x_, ty = t / tiles_x_;
  const int x0 = tx * kTile, y0 = ty * kTile;
  const int x1 = std::min(st_.width, x0 + kTile) - 1, y1 = std::min(st_.height, y0 + kTile) - 1;
  const raster::SamplePattern& sp = raster::sample_pattern(S);
  const std::size_t npix =
      static_cast<std::size_t>(x1 - x0 + 1) * static_cast<std::size_t>(y1 - y0 + 1);
  const std::size_t nsamples = npix * static_cast<std::size_t>(S);
  thread_local std::vector<double> depth;
  // Per sample the visible triangle, as its index in `tris` (0: none, tris[0] is null): half
  // the memory traffic of a pointer per sample.
  thread_local std::vector<std::uint32_t> id;
  thread_local std::vector<const Tri*> tris;
  tris.assign(1, nullptr);
  thread_local std::vector<Frag> frags;
  thread_local std::vector<Eigen::Vector4d> colors;
  thread_local std::vector<std::uint8_t> color8;
  thread_local std::vector<float> colorf;
  thread_local std::vector<std::uint8_t> uniform;
  // A tile no triangle touches is background at every sample: each pixel is the value its
  // uniform samples would resolve to, stored directly (280 of the benchmark frame's 510 tiles:
  // no triangle is binned there).
  bool binned = !translucent_order_.empty();
  for (const Chunk& c : chunks_)
    binned |=
        !objects_[static_cast<std::size_t>(c.object)].translucent &&
        c.bin_offset[static_cast<std::size_t>(t)] < c.bin_offset[static_cast<std::size_t>(t) + 1];
  if (!binned) return background_tile(x0, y0, x1, y1, fb);
  depth.assign(nsamples, std::numeric_limits<double>::infinity());
  id.assign(nsamples, 0);
  if (fb.target == RenderTarget::rgba8)
    color8.resize(4 * nsamples);
  else
    colorf.resize(4 * nsamples);
  const TileView view{x0, y0, x1, y1, sp, depth, frags, colors, color8, colorf, uniform};
  // Visibility of the opaque objects, in submission order, at every sample.
  // (Everything the per-pixel test reads is a local copy: the stores to the id array could
  // otherwise alias the tile's and the setup's ints, and the compiler would reload them.)
  double* const depth_at = depth.data();
  std::uint32_t* const id_at = id.data();
  const std::size_t row = static_cast<std::size_t>(x1 - x0 + 1);
  for (const Chunk& c : chunks_) {
    if (objects_[static_cast<std::size_t>(c.object)].translucent) continue;
    for (std::uint32_t k = c.bin_offset[static_cast<std::size_t>(t)];
         k < c.bin_offset[static_cast<std::size_t>(t) + 1]; ++k) {
      const Tri& tr = c.tris[c.bin_items[k]];
      const SampleDepths<S> sd(tr.s, sp);
      const auto me = static_cast<std::uint32_t>(tris.size());
      tris.push_back(&tr);
      cover<S>(tr.s, sp, x0, y0, x1, y1,
               [sd, me, depth_at, id_at, row, x0, y0](int x, int y, unsigned mask) {
                 const std::size_t p =
                     (static_cast<std::size_t>(y - y0) * row + static_cast<std::size_t>(x - x0)) *
                     static_cast<std::size_t>(S);
                 sd.test(x, y, mask, depth_at + p, id_at + p, me);
               });
    }
  }
  constexpr unsigned full = (1u << S) - 1;
  // A pixel one fragment covers wholly holds its color in sample 0 only and is marked uniform:
  // the resolve copies it (the mean of equal samples is that value exactly, sRGB included). Not
  // when translucent objects will blend into the samples.
  const bool compact = S > 1 && translucent_order_.empty();
  uniform.assign(compact ? npix : 0, 0);
  // Colors into the samples a fragment covers: bytes as the target stores them, or floats.
  const auto put8 = [&](const Frag& f, const Rgba8& v) {
    std::uint8_t* out = &color8[4 * view.sample(f.x, f.y, 0)];
    if (compact && f.mask == full) {
      uniform[view.local(f.x, f.y)] = 1;
      std::memcpy(out, v.data(), 4);
    } else if (f.mask == full) {
      for (int j = 0; j < S; ++j) std::memcpy(out + 4 * j, v.data(), 4);
    } else {
      for (int j = 0; j < S; ++j)
        if (f.mask >> j & 1) std::memcpy(out + 4 * j, v.data(), 4);
    }
  };
  const auto put = [&](const Frag& f, const Eigen::Vector4d& c) {
    if (fb.target == RenderTarget::rgba8) return put8(f, to_rgba8(fb, c));
    const float v[4] = {static_cast<float>(c[0]), static_cast<float>(c[1]),
                        static_cast<float>(c[2]), static_cast<float>(c[3])};
    float* out = &colorf[4 * view.sample(f.x, f.y, 0)];
    const bool one = compact && f.mask == full;
    if (one) uniform[view.local(f.x, f.y)] = 1;
    for (int j = 0; j < (one ? 1 : S); ++j)
      if (f.mask >> j & 1) std::memcpy(out + 4 * j, v, sizeof v);
  };
  // Fragments: per pixel one per distinct triangle among its samples (in sample order),
  // covering the samples that triangle won; then grouped by object (a stable counting sort)
  // and shaded in batches, once per pixel per triangle. Pixels with uncovered samples go to
  // the background list.
  // At most S fragments per pixel and one background entry: the arrays are sized once for the
  // worst case (kept from tile to tile) and filled through a count.
  thread_local std::vector<Frag> all;
  thread_local std::vector<Frag> empty;
  if (all.size() < nsamples) all.resize(nsamples);
  if (empty.size() < npix) empty.resize(npix);
  Frag* const all_at = all.data();
  Frag* const empty_at = empty.data();
  std::size_t nall = 0, nempty = 0;
  const Tri* const* const tri_of = tris.data();
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const std::uint32_t* ids = id_at + view.sample(x, y, 0);
      const SampleIds<S> pixel_ids(ids);
      const unsigned m0 = pixel_ids.equal(ids[0]);
      if (m0 == full) {
        if (ids[0])
          all_at[nall++] = {x, y, tri_of[ids[0]], full};
        else
          empty_at[nempty++] = {x, y, nullptr, full};
        continue;
      }
      // The pixel's samples by the triangle they show, in the order of their first sample:
      // each class is one mask, found by one comparison of all S ids with its first.
      std::uint32_t cid[S];
      unsigned cmask[S];
      std::size_t n = 0;
      unsigned none = 0;
      for (unsigned left = full, m = m0;;) {
        const std::uint32_t v = ids[std::countr_zero(left)];
        if (v)
          cid[n] = v, cmask[n++] = m;
        else
          none = m;
        left &= ~m;
        if (!left) break;
        m = pixel_ids.equal(ids[std::countr_zero(left)]);
      }
      // Triangles of one smooth piece of surface meet inside the pixel: one fragment, shaded
      // for the triangle with the most samples (see merge_fragments).
      if (n > 1) n = merge_fragments(cid, cmask, n, tri_of);
      for (std::size_t k = 0; k < n; ++k) all_at[nall++] = {x, y, tri_of[cid[k]], cmask[k]};
      if (none) empty_at[nempty++] = {x, y, nullptr, none};
    }
  const std::span<const Frag> all_frags(all_at, nall), empty_frags(empty_at, nempty);
  thread_local std::vector<std::size_t> start, fill;
  const std::size_t nobj = objects_.size();
  std::span<const Frag> grouped(all_frags);
  start.assign(nobj + 1, 0);
  if (nobj == 1) {
    start[1] = nall;
  } else if (nobj > 1) {
    for (const Frag& f : all_frags) ++start[static_cast<std::size_t>(f.tri->object) + 1];
    for (std::size_t i = 0; i < nobj; ++i) start[i + 1] += start[i];
    fill.assign(start.begin(), start.end() - 1);
    frags.resize(nall);
    for (const Frag& f : all_frags) frags[fill[static_cast<std::size_t>(f.tri->object)]++] = f;
    grouped = frags;
  }
  long long shaded = 0;
  for (std::size_t oi = 0; oi < nobj; ++oi) {
    const std::size_t b = start[oi], e = start[oi + 1];
    if (b == e) continue;
    const std::span<const Frag> batch = grouped.subspan(b, e - b);
    shade(objects_[oi], batch, colors);
    for (std::size_t k = 0; k < batch.size(); ++k) {
      Eigen::Vector4d c = colors[k];
      c[3] = 1;  // opaque
      put(batch[k], c);
    }
    shaded += static_cast<long long>(batch.size());
  }
  // The background where no opaque object is: the clear color (encoded on an sRGB target, as GL
  // does) or the environment at the pixel center.
  const bool env_bg = st_.background_environment && world_.environment;
  const Rgba8 clear8 = to_rgba8(fb, st_.clear);
  for (const Frag& f : empty_frags) {
    if (env_bg)
      put(f, background(f.x, f.y));
    else if (fb.target == RenderTarget::rgba8)
      put8(f, clear8);
    else
      put(f, st_.clear);
  }
  shaded += draw_translucent<S>(t, view, fb);
  resolve<S>(view, fb);
  if (stats_) {
#pragma omp atomic
    stats_->fragments_shaded += shaded;
  }
}

// The background of an empty tile (as tile_samples stores it through its samples: the clear
// color, encoded on an sRGB target, or the environment at the pixel center).
void Renderer::background_tile(int x0, int y0, int x1, int y1, Framebuffer& fb) const {
  const bool env_bg = st_.background_environment && world_.environment;
  const Rgba8 clear8 = to_rgba8(fb, st_.clear);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const std::size_t p = pixel(x, y);
      if (env_bg)
        store(fb, p, background(x, y));
      else if (fb.target == RenderTarget::rgba8)
        std::memcpy(&fb.rgba8[4 * p], clear8.data(), 4);
      else
        store(fb, p, st_.clear);
    }
}

// The tile's samples into the framebuffer: a box filter. RGBA8: the mean rounded to nearest
// (ties up); on an sRGB target the color channels are decoded, averaged in linear and encoded;
// float: the mean in float.
template <int S>
void Renderer::resolve(const TileView& v, Framebuffer& fb) const {
  const std::size_t row = static_cast<std::size_t>(v.x1 - v.x0 + 1);
  for (int y = v.y0; y <= v.y1; ++y) {
    const std::size_t p = pixel(v.x0, y), q = v.local(v.x0, y);
    if constexpr (S == 1) {
      if (fb.target == RenderTarget::rgba8)
        std::copy_n(&v.color8[4 * q], 4 * row, &fb.rgba8[4 * p]);
      else
        std::copy_n(&v.colorf[4 * q], 4 * row, &fb.rgbaf[4 * p]);
      continue;
    }
    const unsigned half = static_cast<unsigned>(S) / 2, n = static_cast<unsigned>(S);
    if (fb.target == RenderTarget::rgba8) {
      const std::uint8_t* in = &v.color8[4 * q * n];
      std::uint8_t* out = &fb.rgba8[4 * p];
      const std::uint8_t* same = v.uniform.empty() ? nullptr : &v.uniform[q];
      for (std::size_t i = 0; i < row; ++i, in += 4 * n, out += 4) {
        if (same && same[i]) {
          std::memcpy(out, in, 4);
        } else if (fb.srgb) {
          double r = 0, g = 0, b = 0;
          unsigned a = 0;
          for (unsigned j = 0; j < n; ++j)
            r += srgb_decode8(in[4 * j]), g += srgb_decode8(in[4 * j + 1]),
                b += srgb_decode8(in[4 * j + 2]), a += in[4 * j + 3];
          out[0] = srgb_encode8(r / n), out[1] = srgb_encode8(g / n), out[2] = srgb_encode8(b / n);
          out[3] = static_cast<std::uint8_t>((a + half) / n);
        } else {
          // The four channels summed at once in 16-bit lanes of a 64-bit word (bytes 0 and 2 in
          // lanes 0 and 1, bytes 1 and 3 in lanes 2 and 3; at most 8 · 255 each), rounded and
          // divided by the power of two S in place: what a lane's shift lets in from the lane
          // above lands above its low byte and is masked away.
          constexpr int shift = std::countr_zero(static_cast<unsigned>(S));
          std::uint64_t acc = 0x0001000100010001ull * half;
          for (unsigned j = 0; j < n; ++j) {
            std::uint32_t w;
            std::memcpy(&w, in + 4 * j, 4);
            acc += (w & 0x00FF00FFu) | (static_cast<std::uint64_t>(w & 0xFF00FF00u) << 24);
          }
          const std::uint64_t r = (acc >> shift) & 0x00FF00FF00FF00FFull;
          const std::uint32_t w = static_cast<std::uint32_t>(r & 0x00FF00FFu) |
                                  static_cast<std::uint32_t>((r >> 24) & 0xFF00FF00u);
          std::memcpy(out, &w, 4);
        }
      }
    } else {
      const float* in = &v.colorf[4 * q * n];
      float* out = &fb.rgbaf[4 * p];
      const std::uint8_t* same = v.uniform.empty() ? nullptr : &v.uniform[q];
      for (std::size_t i = 0; i < row; ++i, in += 4 * n, out += 4)
        for (int c = 0; c < 4; ++c) {
          if (same && same[i]) {
            out[c] = in[c];
            continue;
          }
          double sum = 0;
          for (unsigned j = 0; j < n; ++j) sum += in[4 * j + static_cast<unsigned>(c)];
          out[c] = static_cast<float>(sum / n);
        }
    }
  }
}

}  // namespace wrinkle::detail::pipeline
