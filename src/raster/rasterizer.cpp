// Rasterization (rules in include/wrinkle/raster/rasterizer.hpp).
#include "wrinkle/raster/rasterizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace wrinkle {

namespace {

struct ClipVertex {
  Vec4 p;     // clip coordinates
  Vec3 bary;  // weights of the original triangle's vertices
};

// Clips the polygon against plane k: 0..5 = x ≥ −w, x ≤ w, y ≥ −w, y ≤ w, z ≥ −w, z ≤ w.
int clip_plane(const ClipVertex* in, int n, ClipVertex* out, int k) {
  const auto dist = [k](const Vec4& p) {
    const int axis = k / 2;
    return k % 2 == 0 ? p.w() + p[axis] : p.w() - p[axis];
  };
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % n];
    const double da = dist(a.p), db = dist(b.p);
    if (da >= 0) out[m++] = a;
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      out[m++] = {a.p + t * (b.p - a.p), a.bary + t * (b.bary - a.bary)};
    }
  }
  return m;
}

constexpr std::int64_t kSub = 256;  // sub-pixel steps per pixel
constexpr double kMaxSpan = 1e12;   // |x|, |y| ≤ kMaxSpan · w after near/far clipping

struct Snapped {
  std::int64_t x, y;
};

inline std::int64_t edge(const Snapped& a, const Snapped& b, std::int64_t px, std::int64_t py) {
  return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

// Top-left rule for a counter-clockwise triangle in y-up window coordinates.
inline bool top_left(const Snapped& a, const Snapped& b) {
  const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
  return (dy == 0 && dx < 0) || dy < 0;
}

void raster_subtriangle(const ClipVertex (&v)[3], const Vec3 (&win)[3], const RasterOptions& o,
                        const std::function<void(const Fragment&)>& emit) {
  Snapped s[3];
  for (int i = 0; i < 3; ++i)
    s[i] = {static_cast<std::int64_t>(std::llround(win[i].x() * kSub)),
            static_cast<std::int64_t>(std::llround(win[i].y() * kSub))};
  std::int64_t area = edge(s[0], s[1], s[2].x, s[2].y);
  if (area == 0) return;  // degenerate after snapping
  const bool front = area > 0;
  if (!front && o.cull_back) return;
  int idx[3] = {0, 1, 2};
  if (!front) std::swap(idx[1], idx[2]), area = -area;  // make it counter-clockwise
  const Snapped a = s[idx[0]], b = s[idx[1]], c = s[idx[2]];
  // Bounding box in pixels, clamped to the viewport (clipping keeps it there up to rounding).
  const auto lo = [](std::int64_t q) { return static_cast<int>((q - kSub / 2 + kSub - 1) / kSub); };
  const int x0 = std::max(0, lo(std::min({a.x, b.x, c.x}))), y0 = std::max(0, lo(std::min({a.y, b.y, c.y})));
  const int x1 = std::min(o.width - 1, static_cast<int>((std::max({a.x, b.x, c.x}) - kSub / 2) / kSub));
  const int y1 = std::min(o.height - 1, static_cast<int>((std::max({a.y, b.y, c.y}) - kSub / 2) / kSub));
  const bool tl0 = top_left(b, c), tl1 = top_left(c, a), tl2 = top_left(a, b);
  const double exact_area = (win[1].x() - win[0].x()) * (win[2].y() - win[0].y()) -
                            (win[1].y() - win[0].y()) * (win[2].x() - win[0].x());
  const double inv_exact = 1.0 / exact_area;
  for (int y = y0; y <= y1; ++y) {
    const std::int64_t py = static_cast<std::int64_t>(y) * kSub + kSub / 2;
    for (int x = x0; x <= x1; ++x) {
      const std::int64_t px = static_cast<std::int64_t>(x) * kSub + kSub / 2;
      const std::int64_t e0 = edge(b, c, px, py), e1 = edge(c, a, px, py), e2 = edge(a, b, px, py);
      if (e0 < 0 || e1 < 0 || e2 < 0) continue;
      if ((e0 == 0 && !tl0) || (e1 == 0 && !tl1) || (e2 == 0 && !tl2)) continue;
      // Coverage was decided on the snapped grid; the weights come from the exact window
      // coordinates, so that interpolated points land on the pixel centre's ray.
      double l[3];
      const double cx = x + 0.5, cy = y + 0.5;
      for (int i = 0; i < 3; ++i) {
        const Vec3 &p1 = win[(i + 1) % 3], &p2 = win[(i + 2) % 3];
        l[i] = ((p2.x() - p1.x()) * (cy - p1.y()) - (p2.y() - p1.y()) * (cx - p1.x())) * inv_exact;
      }
      Fragment f;
      f.x = x, f.y = y, f.front = front;
      f.depth = l[0] * win[0].z() + l[1] * win[1].z() + l[2] * win[2].z();
      // Perspective-correct: weights / w, renormalised, then mapped to the original triangle.
      double q[3], sum = 0;
      for (int i = 0; i < 3; ++i) sum += q[i] = l[i] / v[i].p.w();
      Vec3 bary = Vec3::Zero();
      for (int i = 0; i < 3; ++i) bary += (q[i] / sum) * v[i].bary;
      f.bary = bary;
      emit(f);
    }
  }
}

}  // namespace

void rasterize_triangle(const Vec4 (&clip)[3], const RasterOptions& o, const std::function<void(const Fragment&)>& emit) {
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
    throw std::invalid_argument("rasterize: viewport must be 1 … 16384 pixels a side");
  for (const Vec4& p : clip)
    if (!p.allFinite()) return;
  ClipVertex buf_a[9], buf_b[9];
  int n = 3;
  for (int i = 0; i < 3; ++i) buf_a[i] = {clip[i], Vec3::Unit(i)};
  ClipVertex* in = buf_a;
  ClipVertex* out = buf_b;
  // Near and far first: afterwards w > 0 bounds the x and y planes' interpolation error.
  for (int k : {4, 5}) {
    n = clip_plane(in, n, out, k);
    std::swap(in, out);
  }
  if (n < 3) return;
  // A vertex more than 1e12 viewport widths outside cannot be clipped to sub-pixel accuracy in
  // double precision (the intersection's error is ~|x| · 1e-16): such triangles are skipped.
  for (int i = 0; i < n; ++i)
    if (!(std::abs(in[i].p.x()) <= kMaxSpan * in[i].p.w() && std::abs(in[i].p.y()) <= kMaxSpan * in[i].p.w())) return;
  for (int k = 0; k < 4 && n > 0; ++k) {
    n = clip_plane(in, n, out, k);
    std::swap(in, out);
  }
  if (n < 3) return;
  Vec3 win[9];
  for (int i = 0; i < n; ++i) {
    const Vec4& p = in[i].p;
    if (!(p.w() > 0)) return;  // only the w = 0 point of a degenerate triangle survives: skip
    win[i] = Vec3((p.x() / p.w() + 1) * 0.5 * o.width, (p.y() / p.w() + 1) * 0.5 * o.height, (p.z() / p.w() + 1) * 0.5);
  }
  for (int i = 1; i + 1 < n; ++i) {  // fan of the clipped polygon
    const ClipVertex sub[3] = {in[0], in[i], in[i + 1]};
    const Vec3 w3[3] = {win[0], win[i], win[i + 1]};
    raster_subtriangle(sub, w3, o, emit);
  }
}

}  // namespace wrinkle
