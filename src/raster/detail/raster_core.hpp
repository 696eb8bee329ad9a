// Internal: the pieces of triangle rasterization (rules in include/wrinkle/raster/rasterizer.hpp),
// shared by rasterize_triangle() and the tiled renderer so that both follow the same rules
// bit for bit: clipping, window mapping, triangle setup (snapped edges, top-left biases, depth
// plane) and the scan of a rectangle of pixels.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "wrinkle/raster/camera.hpp"

namespace wrinkle::raster {

struct ClipVertex {
  Vec4 p;     // clip coordinates
  Vec3 bary;  // weights of the original triangle's vertices
};

inline constexpr std::int64_t kSub = 256;  // sub-pixel steps per pixel
inline constexpr double kMaxSpan = 1e12;   // |x|, |y| ≤ kMaxSpan · w after near/far clipping
inline constexpr int kMaxClipped = 10;     // 3 vertices + one per plane (7 planes)

/// The standard multisample positions (those of GL implementations and Direct3D), in 1/256
/// pixel from the pixel's lower-left corner: every one is a multiple of 1/16 pixel, so each
/// lies exactly on the snapped grid. 1×: the center.
struct SamplePattern {
  int count;
  std::int32_t x[8], y[8];
};
inline const SamplePattern& sample_pattern(int samples) {
  static constexpr SamplePattern k1{1, {128}, {128}};
  static constexpr SamplePattern k2{2, {192, 64}, {192, 64}};
  static constexpr SamplePattern k4{4, {96, 224, 32, 160}, {32, 96, 160, 224}};
  static constexpr SamplePattern k8{
      8, {144, 112, 208, 80, 48, 16, 176, 240}, {80, 176, 144, 48, 208, 112, 240, 16}};
  return samples == 8 ? k8 : samples == 4 ? k4 : samples == 2 ? k2 : k1;
}

/// Clips the polygon against the plane dot(plane, p) ≥ 0 (Sutherland–Hodgman).
inline int clip_against(const ClipVertex* in, int n, ClipVertex* out, const Vec4& plane) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % n];
    const double da = plane.dot(a.p), db = plane.dot(b.p);
    if (da >= 0) out[m++] = a;
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      out[m++] = {a.p + t * (b.p - a.p), a.bary + t * (b.bary - a.bary)};
    }
  }
  return m;
}

/// True when the vertex needs no clipping: finite, w > 0 and inside all six planes.
inline bool inside_frustum(const Vec4& p) {
  return p.w() > 0 && std::abs(p.x()) <= p.w() && std::abs(p.y()) <= p.w() &&
         std::abs(p.z()) <= p.w();
}

/// Clips a triangle to the view volume (and optionally a user plane in clip coordinates,
/// as glClipPlane). Returns the vertex count of the clipped polygon in `out` (0 if nothing
/// is left or the triangle is skipped: non-finite, beyond kMaxSpan, or reaching w ≤ 0).
inline int clip_triangle(const Vec4 (&clip)[3], ClipVertex (&out)[kMaxClipped],
                         const Vec4* user_plane) {
  for (const Vec4& p : clip)
    if (!p.allFinite()) return 0;
  ClipVertex buf[kMaxClipped];
  ClipVertex* in = out;
  ClipVertex* tmp = buf;
  int n = 3;
  for (int i = 0; i < 3; ++i) in[i] = {clip[i], Vec3::Unit(i)};
  const auto apply = [&](const Vec4& plane) {
    n = clip_against(in, n, tmp, plane);
    std::swap(in, tmp);
  };
  // Near and far first: afterwards w > 0 bounds the x and y planes' interpolation error.
  apply(Vec4(0, 0, 1, 1));
  if (n >= 3) apply(Vec4(0, 0, -1, 1));
  if (n >= 3 && user_plane) apply(*user_plane);
  if (n < 3) return 0;
  // A vertex more than 1e12 viewport widths outside cannot be clipped to sub-pixel accuracy in
  // double precision (the intersection's error is ~|x| · 1e-16): such triangles are skipped.
  for (int i = 0; i < n; ++i)
    if (!(std::abs(in[i].p.x()) <= kMaxSpan * in[i].p.w() &&
          std::abs(in[i].p.y()) <= kMaxSpan * in[i].p.w()))
      return 0;
  apply(Vec4(1, 0, 0, 1));
  if (n >= 3) apply(Vec4(-1, 0, 0, 1));
  if (n >= 3) apply(Vec4(0, 1, 0, 1));
  if (n >= 3) apply(Vec4(0, -1, 0, 1));
  if (n < 3) return 0;
  for (int i = 0; i < n; ++i) {
    // Only the w = 0 point of a degenerate triangle survives with w ≤ 0; a subnormal w makes 1/w
    // overflow (found by fuzzing): both are skipped, no real camera puts a vertex 1e-300 from the eye.
    if (!(in[i].p.w() >= 1e-300)) return 0;
    // Interpolating between coordinates near ±1.8e308 overflows (found by fuzzing): skip.
    if (!in[i].p.allFinite() || !in[i].bary.allFinite()) return 0;
  }
  if (in != out) std::copy(in, in + n, out);
  return n;
}

/// A vertex in window coordinates (origin bottom-left, y up), with 1/w for perspective.
struct WinVertex {
  double x, y, z, inv_w;
};

inline WinVertex to_window(const Vec4& p, int W, int H) {
  const double iw = 1.0 / p.w();
  return {(p.x() * iw + 1) * 0.5 * W, (p.y() * iw + 1) * 0.5 * H, (p.z() * iw + 1) * 0.5, iw};
}

/// A set-up triangle: counter-clockwise, snapped, with its bounding box and depth plane.
struct Setup {
  std::int32_t sx[3], sy[3];  // snapped window coordinates (1/256 pixel), counter-clockwise
  std::int8_t bias[3];        // 0 for a top or left edge (centers on it are covered), 1 otherwise
  std::int8_t slot[3];        // slot[i]: which input vertex is at position i
  bool front;                 // counter-clockwise as given
  int x0, y0, x1, y1;         // pixel bounding box, clamped to the viewport
  double wx[3], wy[3], inv_w[3];  // unsnapped window coordinates, in the counter-clockwise order
  double z0, dzdx, dzdy;          // z_w = z0 + dzdx (x − wx[0]) + dzdy (y − wy[0])
  double inv_area;                // 1 / twice the unsnapped signed area
};

/// Rounds half away from zero, as std::llround, without the library call (|y| < 2^52).
inline std::int64_t round_half_away(double y) {
  const std::int64_t i = static_cast<std::int64_t>(y);  // truncates towards zero
  const double frac = y - static_cast<double>(i);       // exact
  return i + (frac >= 0.5) - (frac <= -0.5);
}

inline std::int64_t edge(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by,
                         std::int64_t px, std::int64_t py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

/// Sets up a window-space triangle; false when it covers nothing (degenerate after snapping,
/// culled, or outside the viewport). With `multisample`, the pixel box holds every pixel the
/// snapped triangle touches (any sample of it may be covered); otherwise the pixels whose
/// center it may cover.
inline bool setup(const WinVertex (&v)[3], bool cull_back, int W, int H, Setup& s,
                  bool multisample = false) {
  std::int64_t X[3], Y[3];
  for (int i = 0; i < 3; ++i) {
    X[i] = round_half_away(v[i].x * kSub);
    Y[i] = round_half_away(v[i].y * kSub);
  }
  const std::int64_t area = edge(X[0], Y[0], X[1], Y[1], X[2], Y[2]);
  if (area == 0) return false;  // degenerate after snapping
  s.front = area > 0;
  if (!s.front && cull_back) return false;
  const int order[3] = {0, s.front ? 1 : 2, s.front ? 2 : 1};
  for (int i = 0; i < 3; ++i) {
    const int k = order[i];
    s.slot[i] = static_cast<std::int8_t>(k);
    s.sx[i] = static_cast<std::int32_t>(X[k]);
    s.sy[i] = static_cast<std::int32_t>(Y[k]);
    s.wx[i] = v[k].x, s.wy[i] = v[k].y, s.inv_w[i] = v[k].inv_w;
  }
  // Top-left rule for a counter-clockwise triangle in y-up window coordinates: an edge a → b
  // is top if horizontal going left (interior below), left if going down.
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;  // edge opposite vertex i
    const std::int64_t dx = s.sx[b] - s.sx[a], dy = s.sy[b] - s.sy[a];
    s.bias[i] = (dy == 0 && dx < 0) || dy < 0 ? 0 : 1;
  }
  // Pixels whose sample at offset o (1/256) can lie in [min, max]; floor division (q may be a
  // hair below 0 after clipping).
  const std::int64_t o_lo = multisample ? 1 : kSub / 2, o_hi = multisample ? kSub - 1 : kSub / 2;
  const auto floor_div = [](std::int64_t q) {
    return static_cast<int>(q >= 0 ? q / kSub : -((-q + kSub - 1) / kSub));
  };
  const auto lo = [&](std::int64_t q) { return floor_div(q - o_hi + kSub - 1); };
  const auto hi = [&](std::int64_t q) { return floor_div(q - o_lo); };
  s.x0 = std::max(0, lo(std::min({s.sx[0], s.sx[1], s.sx[2]})));
  s.y0 = std::max(0, lo(std::min({s.sy[0], s.sy[1], s.sy[2]})));
  s.x1 = std::min(W - 1, hi(std::max({s.sx[0], s.sx[1], s.sx[2]})));
  s.y1 = std::min(H - 1, hi(std::max({s.sy[0], s.sy[1], s.sy[2]})));
  if (s.x0 > s.x1 || s.y0 > s.y1) return false;
  const double e1x = s.wx[1] - s.wx[0], e1y = s.wy[1] - s.wy[0], e2x = s.wx[2] - s.wx[0],
               e2y = s.wy[2] - s.wy[0];
  const double a2 = e1x * e2y - e1y * e2x;
  if (!(a2 != 0))
    return false;  // the snapped triangle has area, the exact one none: nothing to weight
  s.inv_area = 1.0 / a2;
  const double z[3] = {v[order[0]].z, v[order[1]].z, v[order[2]].z};
  const double dz1 = z[1] - z[0], dz2 = z[2] - z[0];
  s.z0 = z[0];
  s.dzdx = (dz1 * e2y - dz2 * e1y) * s.inv_area;
  s.dzdy = (dz2 * e1x - dz1 * e2x) * s.inv_area;
  return true;
}

/// Screen-space weights of the set-up vertices at window point (x, y) (sum 1 up to rounding).
inline void screen_weights(const Setup& s, double x, double y, double (&l)[3]) {
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    l[i] = ((s.wx[b] - s.wx[a]) * (y - s.wy[a]) - (s.wy[b] - s.wy[a]) * (x - s.wx[a])) * s.inv_area;
  }
}

/// Perspective-correct weights of the set-up vertices at the center of pixel (x, y), in the
/// *input* vertex order.
inline Vec3 perspective_weights(const Setup& s, double x, double y) {
  double l[3];
  screen_weights(s, x, y, l);
  double q[3], sum = 0;
  for (int i = 0; i < 3; ++i) sum += q[i] = l[i] * s.inv_w[i];
  Vec3 b;
  for (int i = 0; i < 3; ++i) b[s.slot[i]] = q[i] / sum;
  return b;
}

/// perspective_weights at (x, y), bit for bit, and their derivatives along x and y (the weights
/// are a ratio of affine functions: ∂b_i = (∂q_i − b_i ∂Σq) / Σq, q_i = l_i / w_i), from one
/// evaluation of the screen weights. The derivatives take one reciprocal: what a footprint
/// needs, not the last bit.
inline void perspective_weights_and_derivatives(const Setup& s, double x, double y, Vec3& b,
                                                Vec3& bx, Vec3& by) {
  double l[3];
  screen_weights(s, x, y, l);
  double q[3], qx[3], qy[3], sum = 0, sx = 0, sy = 0;
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, c = (i + 2) % 3;
    sum += q[i] = l[i] * s.inv_w[i];
    sx += qx[i] = -(s.wy[c] - s.wy[a]) * s.inv_area * s.inv_w[i];
    sy += qy[i] = (s.wx[c] - s.wx[a]) * s.inv_area * s.inv_w[i];
  }
  const double r = 1 / sum;
  for (int i = 0; i < 3; ++i) {
    b[s.slot[i]] = q[i] / sum;
    const double bi = q[i] * r;
    bx[s.slot[i]] = (qx[i] - bi * sx) * r;
    by[s.slot[i]] = (qy[i] - bi * sy) * r;
  }
}

/// z_w at (x, y), clamped to [0, 1] as GL clamps depth (a center covered on the snapped grid
/// may lie a hair outside the exact triangle, where the plane extrapolates; found by fuzzing).
inline double depth_at(double z0, double dzdx, double dzdy, double wx0, double wy0, double x,
                       double y) {
  return std::clamp(z0 + dzdx * (x - wx0) + dzdy * (y - wy0), 0.0, 1.0);
}
inline double depth_at(const Setup& s, double x, double y) {
  return depth_at(s.z0, s.dzdx, s.dzdy, s.wx[0], s.wy[0], x, y);
}

/// The three edge functions of s at the point (px, py) (in 1/256 pixel), less their top-left
/// biases (a point is covered where all three are ≥ 0), and their steps per 1/256 pixel along x
/// and y: exact 64-bit integers.
inline void edge_functions(const Setup& s, std::int64_t px, std::int64_t py, std::int64_t (&ex)[3],
                           std::int64_t (&ey)[3], std::int64_t (&value)[3]) {
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    ex[i] = -(static_cast<std::int64_t>(s.sy[b]) - s.sy[a]);
    ey[i] = static_cast<std::int64_t>(s.sx[b]) - s.sx[a];
    value[i] = edge(s.sx[a], s.sy[a], s.sx[b], s.sy[b], px, py) - s.bias[i];
  }
}

/// Calls f(x, y) for every covered pixel center inside [rx0, rx1] × [ry0, ry1] (inclusive), in
/// rows from the bottom, left to right. Edge functions are stepped incrementally in exact
/// 64-bit integer arithmetic. A row's covered centers are one run: each edge's test is monotone
/// along x (its function steps by a constant), and so is their conjunction; the row ends at the
/// first uncovered center after the run.
template <class F>
inline void scan(const Setup& s, int rx0, int ry0, int rx1, int ry1, F&& f) {
  const int x0 = std::max(s.x0, rx0), x1 = std::min(s.x1, rx1);
  const int y0 = std::max(s.y0, ry0), y1 = std::min(s.y1, ry1);
  if (x0 > x1 || y0 > y1) return;
  std::int64_t dx[3], dy[3], row[3];
  edge_functions(s, static_cast<std::int64_t>(x0) * kSub + kSub / 2,
                 static_cast<std::int64_t>(y0) * kSub + kSub / 2, dx, dy, row);
  for (int i = 0; i < 3; ++i) dx[i] *= kSub, dy[i] *= kSub;  // steps of one pixel
  for (int y = y0; y <= y1; ++y) {
    std::int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    int x = x0;
    while (x <= x1 && (e0 | e1 | e2) < 0) ++x, e0 += dx[0], e1 += dx[1], e2 += dx[2];
    for (; x <= x1 && (e0 | e1 | e2) >= 0; ++x, e0 += dx[0], e1 += dx[1], e2 += dx[2]) f(x, y);
    row[0] += dy[0], row[1] += dy[1], row[2] += dy[2];
  }
}

/// Calls f(x, y, mask) for every pixel inside [rx0, rx1] × [ry0, ry1] (inclusive) with a
/// covered sample of `pattern`: bit k of mask is sample k. The same exact edge functions as
/// scan(), evaluated at the samples (offsets from the pixel's corner, constant per edge). N:
/// the pattern's sample count when known at compile time, else 0.
template <int N = 0, class F>
inline void scan_samples(const Setup& s, const SamplePattern& pattern, int rx0, int ry0, int rx1,
                         int ry1, F&& f_) {
  // A local copy of the callback: nothing it stores through can alias its captures.
  std::decay_t<F> f(f_);
  const int x0 = std::max(s.x0, rx0), x1 = std::min(s.x1, rx1);
  const int y0 = std::max(s.y0, ry0), y1 = std::min(s.y1, ry1);
  if (x0 > x1 || y0 > y1) return;
  const int n = N > 0 ? N : pattern.count;
  std::int64_t ex[3], ey[3], dx[3], dy[3], row[3], off[3][8];
  edge_functions(s, static_cast<std::int64_t>(x0) * kSub, static_cast<std::int64_t>(y0) * kSub, ex,
                 ey, row);
  for (int i = 0; i < 3; ++i) {
    dx[i] = ex[i] * kSub, dy[i] = ey[i] * kSub;
    for (int k = 0; k < n; ++k) off[i][k] = ex[i] * pattern.x[k] + ey[i] * pattern.y[k];
  }
#if defined(__SSE2__)
  if constexpr (N >= 2 && N % 2 == 0) {
    // Two samples per SSE2 register (x86-64's baseline): the same 64-bit sums, and the signs of
    // their OR read off by movmskpd.
    constexpr int H = N / 2;
    __m128i step[3], o[3][H];
    for (int i = 0; i < 3; ++i) {
      step[i] = _mm_set1_epi64x(dx[i]);
      for (int h = 0; h < H; ++h) o[i][h] = _mm_set_epi64x(off[i][2 * h + 1], off[i][2 * h]);
    }
    // A row's pixels with a covered sample lie within one run: where each edge's function at its
    // most favorable sample (reach) is ≥ 0, a half-line per edge. The run is found by stepping
    // those three scalars (as scan() steps the centers), and only its pixels are tested.
    std::int64_t reach[3];
    for (int i = 0; i < 3; ++i) reach[i] = *std::max_element(off[i], off[i] + N);
    for (int y = y0; y <= y1; ++y) {
      std::int64_t r0 = row[0] + reach[0], r1 = row[1] + reach[1], r2 = row[2] + reach[2];
      int x = x0;
      while (x <= x1 && (r0 | r1 | r2) < 0) ++x, r0 += dx[0], r1 += dx[1], r2 += dx[2];
      __m128i e[3][H];
      for (int i = 0; i < 3; ++i) {
        const __m128i at = _mm_set1_epi64x(row[i] + (x - x0) * dx[i]);
        for (int h = 0; h < H; ++h) e[i][h] = _mm_add_epi64(at, o[i][h]);
      }
      for (; x <= x1 && (r0 | r1 | r2) >= 0; ++x, r0 += dx[0], r1 += dx[1], r2 += dx[2]) {
        unsigned outside = 0;
        for (int h = 0; h < H; ++h)
          outside |= static_cast<unsigned>(_mm_movemask_pd(
                         _mm_castsi128_pd(_mm_or_si128(_mm_or_si128(e[0][h], e[1][h]), e[2][h]))))
                     << (2 * h);
        const unsigned mask = ~outside & ((1u << N) - 1);
        if (mask) f(x, y, mask);
        for (int i = 0; i < 3; ++i)
          for (int h = 0; h < H; ++h) e[i][h] = _mm_add_epi64(e[i][h], step[i]);
      }
      row[0] += dy[0], row[1] += dy[1], row[2] += dy[2];
    }
    return;
  }
#endif
  for (int y = y0; y <= y1; ++y) {
    std::int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    for (int x = x0; x <= x1; ++x) {
      unsigned mask = 0;
      for (int k = 0; k < n; ++k)
        mask |= static_cast<unsigned>(((e0 + off[0][k]) | (e1 + off[1][k]) | (e2 + off[2][k])) >= 0)
                << k;
      if (mask) f(x, y, mask);
      e0 += dx[0], e1 += dx[1], e2 += dx[2];
    }
    row[0] += dy[0], row[1] += dy[1], row[2] += dy[2];
  }
}

}  // namespace wrinkle::raster
