#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "test_common.hpp"
#include "wrinkle/raster/rasterizer.hpp"

using namespace wrinkle;

namespace {

// A clip-space vertex for window position (x, y) in a W × H viewport (w = 1).
Vec4 at_window(double x, double y, int W, int H, double z = 0) {
  return Vec4(2 * x / W - 1, 2 * y / H - 1, z, 1);
}

std::vector<int> coverage(const std::vector<std::array<Vec4, 3>>& tris, const RasterOptions& o) {
  std::vector<int> count(static_cast<std::size_t>(o.width * o.height), 0);
  for (const auto& t : tris) {
    const Vec4 c[3] = {t[0], t[1], t[2]};
    rasterize_triangle(c, o, [&](const Fragment& f) {
      REQUIRE(f.x >= 0);
      REQUIRE(f.x < o.width);
      REQUIRE(f.y >= 0);
      REQUIRE(f.y < o.height);
      ++count[static_cast<std::size_t>(f.y * o.width + f.x)];
    });
  }
  return count;
}

}  // namespace

TEST_CASE("A fan and a grid cover every pixel exactly once", "[raster]") {
  const RasterOptions o{64, 48, false, {}};
  // Fan around an off-center point, reaching past every edge of the viewport (clipped).
  std::vector<std::array<Vec4, 3>> fan;
  const int n = 37;
  for (int k = 0; k < n; ++k) {
    const double a0 = kTwoPi * k / n, a1 = kTwoPi * (k + 1) / n;
    fan.push_back({at_window(30.3, 21.7, 64, 48),
                   at_window(30.3 + 90 * std::cos(a0), 21.7 + 90 * std::sin(a0), 64, 48),
                   at_window(30.3 + 90 * std::cos(a1), 21.7 + 90 * std::sin(a1), 64, 48)});
  }
  for (int c : coverage(fan, o)) REQUIRE(c == 1);
  // A jittered grid of quads split into two triangles each, vertices on and off pixel centers.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> J(-0.45, 0.45);
  const int G = 9;
  std::vector<Vec2> p;
  for (int j = 0; j <= G; ++j)
    for (int i = 0; i <= G; ++i) {
      const bool edge = i == 0 || j == 0 || i == G || j == G;
      const double x = i * 64.0 / G + (edge ? 0 : J(rng) * 3),
                   y = j * 48.0 / G + (edge ? 0 : J(rng) * 3);
      p.emplace_back(i % 3 == 0 ? std::round(x) + 0.5 : x, y);  // some vertices exactly on centers
    }
  std::vector<std::array<Vec4, 3>> grid;
  const auto V = [&](int i, int j) {
    const Vec2 q = p[static_cast<std::size_t>(j * (G + 1) + i)];
    return at_window(q.x(), q.y(), 64, 48);
  };
  for (int j = 0; j < G; ++j)
    for (int i = 0; i < G; ++i) {
      grid.push_back({V(i, j), V(i + 1, j), V(i + 1, j + 1)});
      grid.push_back({V(i, j), V(i + 1, j + 1), V(i, j + 1)});
    }
  for (int c : coverage(grid, o)) REQUIRE(c == 1);
}

TEST_CASE("Top-left rule on axis-aligned edges", "[raster]") {
  // A rectangle whose edges pass exactly through pixel centers: x = 2.5 … 6.5, y = 1.5 … 4.5.
  const RasterOptions o{10, 8, false, {}};
  const Vec4 a = at_window(2.5, 1.5, 10, 8), b = at_window(6.5, 1.5, 10, 8),
             c = at_window(6.5, 4.5, 10, 8), d = at_window(2.5, 4.5, 10, 8);
  const std::vector<int> cov = coverage({{a, b, c}, {a, c, d}}, o);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) {
      // Left edge (x = 2.5) and bottom edge... in y-up coordinates the *top* edge y = 4.5 is
      // included and the bottom one y = 1.5 is not; left x = 2.5 included, right x = 6.5 not.
      const bool inside = x >= 2 && x <= 5 && y >= 2 && y <= 4;
      INFO("pixel " << x << ", " << y);
      CHECK(cov[static_cast<std::size_t>(y * 10 + x)] == (inside ? 1 : 0));
    }
}

TEST_CASE("Perspective-correct barycentrics and near-plane clipping", "[raster]") {
  // A tilted plane z = −2 − 0.5 y (camera space), seen through gluPerspective; it crosses the
  // near plane, so part of it is clipped. Every fragment's interpolated point must lie on the
  // viewing ray through its pixel center, and its (u, v) be the plane's own.
  const int W = 80, H = 60;
  const Mat4 P = perspective(60, double(W) / H, 0.5, 20);
  const Vec3 q[3] = {Vec3(-3, -3, -0.2), Vec3(3, -3, -0.2),
                     Vec3(0, 4, -6)};  // q[0], q[1] in front of near
  const Vec2 uv[3] = {Vec2(0, 0), Vec2(1, 0), Vec2(0.5, 1)};
  Vec4 clip[3];
  for (int i = 0; i < 3; ++i) clip[i] = P * q[i].homogeneous();
  int fragments = 0;
  double worst_ray = 0, worst_uv = 0;
  rasterize_triangle(clip, {W, H, false, {}}, [&](const Fragment& f) {
    ++fragments;
    const Vec3 point = f.bary[0] * q[0] + f.bary[1] * q[1] + f.bary[2] * q[2];
    CHECK(f.bary.sum() == Approx(1).epsilon(1e-12));
    CHECK(point.z() <= -0.5 + 1e-9);  // in front of the near plane
    CHECK(f.depth >= 0);
    CHECK(f.depth <= 1);
    // Project the interpolated point: it must land on the pixel center.
    const Vec4 c = P * point.homogeneous();
    const double xw = (c.x() / c.w() + 1) * W / 2, yw = (c.y() / c.w() + 1) * H / 2;
    worst_ray = std::max({worst_ray, std::abs(xw - (f.x + 0.5)), std::abs(yw - (f.y + 0.5))});
    // Depth is z_w of that point.
    CHECK(f.depth == Approx((c.z() / c.w() + 1) / 2).margin(1e-9));
    // (u, v) against the analytic (u, v): intersect the pixel's ray with the triangle's plane
    // and take the barycentric coordinates of the hit point.
    const Vec2 t = f.bary[0] * uv[0] + f.bary[1] * uv[1] + f.bary[2] * uv[2];
    const double tx = std::tan(30 * kPi / 180);
    const Vec3 ray(((f.x + 0.5) * 2 / W - 1) * tx * W / H, ((f.y + 0.5) * 2 / H - 1) * tx, -1);
    const Vec3 nrm = (q[1] - q[0]).cross(q[2] - q[0]);
    const Vec3 X = (nrm.dot(q[0]) / nrm.dot(ray)) * ray;
    const double area = nrm.squaredNorm();
    const double b1 = (X - q[0]).cross(q[2] - q[0]).dot(nrm) / area,
                 b2 = (q[1] - q[0]).cross(X - q[0]).dot(nrm) / area;
    const Vec2 exact = (1 - b1 - b2) * uv[0] + b1 * uv[1] + b2 * uv[2];
    worst_uv = std::max(worst_uv, (t - exact).norm());
  });
  CHECK(fragments > 500);
  CHECK(worst_ray < 1e-6);
  CHECK(worst_uv < 1e-9);
}

TEST_CASE("Degenerate, NaN, infinite, huge and behind-the-eye triangles are safe", "[raster]") {
  const RasterOptions o{16, 16, false, {}};
  const double inf = INFINITY, nan = NAN;
  const std::vector<std::array<Vec4, 3>> bad = {
      {Vec4(0, 0, 0, 1), Vec4(0, 0, 0, 1), Vec4(0.5, 0.5, 0, 1)},     // degenerate
      {Vec4(0, 0, 0, 1), Vec4(0.5, 0, 0, 1), Vec4(1.0, 0, 0, 1)},     // collinear
      {Vec4(nan, 0, 0, 1), Vec4(0.5, 0, 0, 1), Vec4(0, 0.5, 0, 1)},   // NaN
      {Vec4(inf, 0, 0, 1), Vec4(0.5, 0, 0, 1), Vec4(0, 0.5, 0, 1)},   // inf
      {Vec4(0, 0, 0, -1), Vec4(0.5, 0, 0, -1), Vec4(0, 0.5, 0, -1)},  // behind the eye
      {Vec4(-1e30, -1e30, 0, 1), Vec4(1e30, -1e30, 0, 1),
       Vec4(0, 1e30, 0, 1)},                                   // beyond 1e12: skipped
      {Vec4(0, 0, 0, 0), Vec4(0, 0, 0, 0), Vec4(0, 0, 0, 0)},  // w = 0
  };
  for (int c : coverage(bad, o)) CHECK(c == 0);
  // Large but clippable (1e9 viewports): clipped, and it covers the viewport exactly once.
  for (int c : coverage({{Vec4(-1e9, -1e9, 0, 1), Vec4(1e9, -1e9, 0, 1), Vec4(0, 1e9, 0, 1)}}, o))
    CHECK(c == 1);
}

TEST_CASE("Back faces are culled on request", "[raster]") {
  const Vec4 a = at_window(1, 1, 8, 8), b = at_window(7, 1, 8, 8), c = at_window(4, 7, 8, 8);
  int ccw = 0, cw = 0, cw_culled = 0;
  const Vec4 front[3] = {a, b, c}, back[3] = {a, c, b};
  rasterize_triangle(front, {8, 8, true, {}}, [&](const Fragment& f) { ccw += f.front; });
  rasterize_triangle(back, {8, 8, false, {}}, [&](const Fragment& f) { cw += !f.front; });
  rasterize_triangle(back, {8, 8, true, {}}, [&](const Fragment&) { ++cw_culled; });
  CHECK(ccw > 10);
  CHECK(cw == ccw);
  CHECK(cw_culled == 0);
}

TEST_CASE("Overflowing clips and subnormal w are skipped (fuzzing regressions)", "[raster]") {
  const RasterOptions o{24, 16, false, {}};
  int n = 0;
  const auto count = [&](const Fragment& f) {
    ++n;
    REQUIRE(f.x >= 0);
    REQUIRE(f.x < 24);
  };
  // Interpolating between ±1.7e308 overflows to inf.
  const Vec4 a[3] = {Vec4(-1.7e308, 0, 0, 1), Vec4(1.7e308, 0.5, 0, 1), Vec4(0, -1.7e308, 0, 1)};
  rasterize_triangle(a, o, count);
  // A vertex 3e-322 from the eye: 1/w overflows.
  const Vec4 b[3] = {Vec4(-3.1e231, -3.1e231, -3.1e231, 3.1e-322), Vec4(0, 0, 1.8e-307, 1.8e-307),
                     Vec4(3.5e-310, 0, 3.5e-310, 0)};
  rasterize_triangle(b, o, count);
  CHECK(n == 0);
}
