// Multisampling (issue 19): sample positions, per-sample coverage by the snapped edge functions,
// the resolve, per-sample blending, and the supersampled reference.
#include <algorithm>
#include <bit>
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "test_common.hpp"
#include "wrinkle/raster/rasterizer.hpp"
#include "wrinkle/raster/renderer.hpp"
#include "wrinkle/scene/scene.hpp"

using namespace wrinkle;

namespace {

// A quad of two triangles sharing their diagonal (welded: four vertices), at z = 0.
RenderObject quad(const Vec2& lo, const Vec2& hi, const Vec3& albedo, double angle = 0) {
  TriangleMesh m;
  const Vec2 c = 0.5 * (lo + hi);
  const double ca = std::cos(angle), sa = std::sin(angle);
  for (const Vec2& p :
       {Vec2(lo.x(), lo.y()), Vec2(hi.x(), lo.y()), Vec2(hi.x(), hi.y()), Vec2(lo.x(), hi.y())}) {
    const Vec2 d = p - c;
    m.positions.emplace_back(c.x() + ca * d.x() - sa * d.y(), c.y() + sa * d.x() + ca * d.y(), 0);
    m.normals.emplace_back(0, 0, 1);
    m.uvs.emplace_back(p.x(), p.y());
  }
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  RenderObject o;
  o.surface = mesh_surface_set(m, "quad", true);
  o.resolution = 1;
  o.material.albedo = albedo;
  o.material.bump_method = NormalMethod::none;
  return o;
}

const Mat4 kView = translate(Vec3(0, 0, -2));
const Mat4 kProj = perspective(40, 1, 0.5, 10);

// The union of the object's triangles' sample masks, per pixel, from rasterize_triangle with the
// renderer's clip coordinates.
std::vector<unsigned> masks(const RenderObject& o, int size, int samples) {
  std::vector<unsigned> out(static_cast<std::size_t>(size * size), 0);
  RasterOptions ro;
  ro.width = ro.height = size;
  ro.cull_back = true;
  ro.samples = samples;
  const Mat4 mvp = kProj * (kView * o.model);
  const TriangleMesh& m = *o.surface.mesh;
  for (const auto& t : m.triangles) {
    const Vec4 clip[3] = {mvp * m.positions[static_cast<std::size_t>(t[0])].homogeneous(),
                          mvp * m.positions[static_cast<std::size_t>(t[1])].homogeneous(),
                          mvp * m.positions[static_cast<std::size_t>(t[2])].homogeneous()};
    rasterize_triangle(clip, ro, [&](const Fragment& f) {
      unsigned& u = out[static_cast<std::size_t>(f.y * size + f.x)];
      CHECK((u & f.mask) == 0);  // the shared diagonal covers each sample once
      u |= f.mask;
    });
  }
  return out;
}

}  // namespace

TEST_CASE("Sample positions are the standard patterns", "[msaa][issue19]") {
  const std::vector<Vec2> four = sample_positions(4);
  const std::vector<Vec2> expected = {Vec2(0.375, 0.125), Vec2(0.875, 0.375), Vec2(0.125, 0.625),
                                      Vec2(0.625, 0.875)};
  REQUIRE(four.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) CHECK(four[k] == expected[k]);
  CHECK(sample_positions(1) == std::vector<Vec2>{Vec2(0.5, 0.5)});
  for (int n : {2, 8}) {
    const std::vector<Vec2> p = sample_positions(n);
    REQUIRE(static_cast<int>(p.size()) == n);
    double mx = 0, my = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      CHECK(p[k].x() > 0);
      CHECK(p[k].x() < 1);
      CHECK(p[k].y() > 0);
      CHECK(p[k].y() < 1);
      CHECK(p[k].x() * 16 == std::floor(p[k].x() * 16));  // on the 1/16 grid
      for (std::size_t j = 0; j < k; ++j) CHECK(p[j] != p[k]);
      mx += p[k].x() / n, my += p[k].y() / n;
    }
    CHECK(mx == 0.5);  // centered on the pixel
    CHECK(my == 0.5);
    // Rows and columns all distinct (n-rooks): each sample sees a new x and a new y.
    for (std::size_t k = 0; k < p.size(); ++k)
      for (std::size_t j = 0; j < k; ++j) {
        CHECK(p[j].x() != p[k].x());
        CHECK(p[j].y() != p[k].y());
      }
  }
  CHECK_THROWS_AS(sample_positions(3), ArgumentError);
  CHECK_THROWS_AS(sample_positions(16), ArgumentError);
}

TEST_CASE("Sample coverage is the snapped edge functions with the top-left rule",
          "[msaa][issue19]") {
  // The rule written out independently: vertices snapped to 1/256 pixel, a sample covered when
  // it is strictly inside the counter-clockwise triangle or on a top or left edge.
  std::mt19937_64 rng(1919);
  std::uniform_real_distribution<double> coord(-1, 1);  // inside the view: no clipping
  const int W = 12, H = 10;
  long long covered = 0;
  for (int samples : {1, 2, 4, 8}) {
    const std::vector<Vec2> pos = sample_positions(samples);
    for (int trial = 0; trial < 150; ++trial) {
      Vec4 clip[3];
      for (Vec4& c : clip) c = Vec4(coord(rng), coord(rng), 0, 1);
      if (trial % 3 == 0)  // vertices on the sample grid: samples exactly on edges
        for (Vec4& c : clip)
          c.x() = std::round((c.x() + 1) * W * 8) / (W * 8) - 1,
          c.y() = std::round((c.y() + 1) * H * 8) / (H * 8) - 1;
      if (trial % 3 == 1) {
        // A sliver across the view at a shallow slope, thinner than a pixel: in a row, the
        // samples it covers can lie in runs apart from each other.
        const double y = 0.8 * coord(rng), rise = 0.3 * coord(rng),
                     thick = 0.02 * (coord(rng) + 1.1);
        clip[0] = Vec4(-0.99, y, 0, 1), clip[1] = Vec4(0.99, y + rise, 0, 1);
        clip[2] = Vec4(0.99, y + rise + thick, 0, 1);
      }
      std::vector<unsigned> got(static_cast<std::size_t>(W * H), 0);
      RasterOptions ro;
      ro.width = W, ro.height = H, ro.samples = samples;
      rasterize_triangle(clip, ro, [&](const Fragment& f) {
        got[static_cast<std::size_t>(f.y * W + f.x)] |= f.mask;
      });
      long long X[3], Y[3];
      for (int i = 0; i < 3; ++i) {
        X[i] = std::llround((clip[i].x() / clip[i].w() + 1) * 0.5 * W * 256);
        Y[i] = std::llround((clip[i].y() / clip[i].w() + 1) * 0.5 * H * 256);
      }
      long long area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
      if (area < 0) std::swap(X[1], X[2]), std::swap(Y[1], Y[2]), area = -area;
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          unsigned want = 0;
          for (int k = 0; k < samples; ++k) {
            const long long px = x * 256LL +
                                 std::llround(pos[static_cast<std::size_t>(k)].x() * 256),
                            py = y * 256LL +
                                 std::llround(pos[static_cast<std::size_t>(k)].y() * 256);
            bool in = area != 0;
            for (int e = 0; e < 3 && in; ++e) {
              const long long ax = X[e], ay = Y[e], bx = X[(e + 1) % 3], by = Y[(e + 1) % 3];
              const long long f = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
              const bool top_left = (by == ay && bx < ax) || by < ay;
              in = f > 0 || (f == 0 && top_left);
            }
            want |= static_cast<unsigned>(in) << k;
          }
          REQUIRE(got[static_cast<std::size_t>(y * W + x)] == want);
          covered += std::popcount(want);
        }
    }
  }
  CHECK(covered > 10000);  // the triangles did cover samples
}

TEST_CASE("The resolve is the mean of the samples: RGBA8, sRGB and float", "[msaa][issue19]") {
  const int size = 24;
  RenderObject o = quad(Vec2(-0.45, -0.3), Vec2(0.35, 0.4), Vec3(0.9, 0.35, 0.05), 0.37);
  RenderSettings s;
  s.width = s.height = size;
  s.ambient = 1;  // no lights: the color is Kd exactly
  s.clear = Vec4(0.1, 0.5, 0.7, 1);
  const auto unorm = [](double x) { return static_cast<int>(std::lround(255 * x)); };
  for (int samples : {2, 4, 8}) {
    s.samples = samples;
    const std::vector<unsigned> cover = masks(o, size, samples);
    int partial = 0, shaded_pixels = 0;
    for (unsigned m : cover)
      partial += m != 0 && std::popcount(m) < samples, shaded_pixels += m != 0;
    REQUIRE(partial > 20);  // the edges cross pixels
    for (int mode = 0; mode < 3; ++mode) {
      s.target = mode == 2 ? RenderTarget::float32 : RenderTarget::rgba8;
      s.framebuffer_srgb = mode == 1;
      RenderStats st;
      const Image img = render({o}, kView, kProj, {}, s);
      World w;
      w.objects = {o};
      render(w, kView, kProj, s, &st);
      CHECK(st.fragments_shaded == shaded_pixels);  // once per pixel: the diagonal is shared
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
          const int k = std::popcount(cover[static_cast<std::size_t>(y * size + x)]);
          for (int c = 0; c < 3; ++c) {
            const double kd = o.material.albedo[c], bg = s.clear[c];
            const double got = img.at(x, y, c);
            if (mode == 0) {
              const int want = (k * unorm(kd) + (samples - k) * unorm(bg) + samples / 2) / samples;
              REQUIRE(unorm(got) == want);
            } else if (mode == 1) {
              const double lin = (k * srgb_decode8(srgb_encode8(kd)) +
                                  (samples - k) * srgb_decode8(srgb_encode8(bg))) /
                                 samples;
              REQUIRE(unorm(got) == srgb_encode8(lin));
            } else {
              REQUIRE(got == Approx((k * kd + (samples - k) * bg) / samples).margin(1e-6));
            }
          }
        }
    }
  }
}

TEST_CASE("MSAA blends translucent fragments per sample", "[msaa][issue19]") {
  const int size = 24, S = 4;
  RenderObject back = quad(Vec2(-1, -1), Vec2(1, 1), Vec3(0.2, 0.6, 0.3));
  RenderObject glass = quad(Vec2(-0.4, -0.35), Vec2(0.3, 0.3), Vec3(0.9, 0.2, 0.6), 0.5);
  glass.model = translate(Vec3(0, 0, 0.1));
  glass.material.opacity = 0.6;
  RenderSettings s;
  s.width = s.height = size;
  s.ambient = 1;
  s.samples = S;
  const Image img = render({back, glass}, kView, kProj, {}, s);
  const std::vector<unsigned> cover = masks(glass, size, S);
  BlendState bs;
  bs.src_rgb = bs.src_alpha = BlendFactor::src_alpha;
  bs.dst_rgb = bs.dst_alpha = BlendFactor::one_minus_src_alpha;
  const auto u8 = [](double x) { return static_cast<std::uint8_t>(std::lround(255 * x)); };
  const Rgba8 dst = {u8(0.2), u8(0.6), u8(0.3), 255};
  const Rgba8 over = blend8(bs, {u8(0.9), u8(0.2), u8(0.6), u8(0.6)}, dst);
  int partial = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const int k = std::popcount(cover[static_cast<std::size_t>(y * size + x)]);
      partial += k > 0 && k < S;
      for (std::size_t c = 0; c < 4; ++c)
        REQUIRE(std::lround(img.at(x, y, static_cast<int>(c)) * 255) ==
                (k * over[c] + (S - k) * dst[c] + S / 2) / S);
    }
  CHECK(partial > 20);
}

TEST_CASE("MSAA changes only the pixels with partly covered samples", "[msaa][issue19]") {
  // Shading is once per pixel at its center: where all samples belong to one fragment the
  // pixel is the 1x pixel exactly (here a bumped torus, exact normals, several triangles per
  // pixel in places).
  const Scene scene = make_scene(read_spec_argument(R"({
    "camera": {"view": [{"translate": [0, 0, -3.6]}], "fovy": 40},
    "lights": [{"position": [3, 4, 2]}],
    "objects": [{"surface": {"type": "torus", "major_radius": 1, "minor_radius": 0.4},
                 "bump": {"type": "waves", "amplitude": 0.01, "fu": 20, "fv": 20},
                 "model": [{"rotate_x": -60}], "resolution": [60, 24],
                 "material": {"specular": 0.6, "shininess": 64}}],
    "settings": {"width": 96, "height": 64}})"));
  RenderSettings s = scene.settings;
  const Image one = render(scene.world, scene.view, scene.projection(), s);
  s.samples = 4;
  const Image four = render(scene.world, scene.view, scene.projection(), s);
  s.threads = 3;
  const Image four3 = render(scene.world, scene.view, scene.projection(), s);
  int same = 0, differ = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 96; ++x) {
      bool eq = true;
      for (int c = 0; c < 4; ++c) {
        eq = eq && one.at(x, y, c) == four.at(x, y, c);
        REQUIRE(four.at(x, y, c) == four3.at(x, y, c));  // bit-identical at any thread count
      }
      (eq ? same : differ) += 1;
    }
  CHECK(differ > 100);  // the silhouettes
  CHECK(same > 3000);   // the interior
}

TEST_CASE("A supersampled edge converges to the pixel's covered area", "[msaa][issue19]") {
  const int size = 16, K = 16;
  RenderObject o = quad(Vec2(-0.5, -0.4), Vec2(0.4, 0.45), Vec3(1, 1, 1), 0.3);
  RenderSettings s;
  s.width = s.height = size;
  s.ambient = 1;
  s.clear = Vec4(0, 0, 0, 1);
  s.target = RenderTarget::float32;
  s.supersample = 1;
  const Image plain = render({o}, kView, kProj, {}, s);
  s.supersample = K;
  const Image ref = render({o}, kView, kProj, {}, s);
  // The covered area of each pixel, exactly: the quad in window coordinates (a parallelogram
  // under this camera: the quad is parallel to the image plane) clipped to the pixel square.
  const Mat4 mvp = kProj * kView;
  std::vector<Vec2> poly;
  for (const Vec3& p : o.surface.mesh->positions) {
    const Vec4 c = mvp * p.homogeneous();
    poly.emplace_back((c.x() / c.w() + 1) * 0.5 * size, (c.y() / c.w() + 1) * 0.5 * size);
  }
  const auto clip_area = [&](int px, int py) {
    std::vector<Vec2> cur = poly;
    const auto cut = [&](auto inside, auto cross) {
      std::vector<Vec2> out;
      for (std::size_t i = 0; i < cur.size(); ++i) {
        const Vec2 a = cur[i], b = cur[(i + 1) % cur.size()];
        if (inside(a)) out.push_back(a);
        if (inside(a) != inside(b)) out.push_back(cross(a, b));
      }
      cur = out;
    };
    for (int side = 0; side < 4; ++side) {
      const int axis = side % 2;
      const double bound = side < 2 ? (axis ? py : px) : (axis ? py + 1 : px + 1);
      const bool lower = side < 2;
      cut([&](const Vec2& p) { return lower ? p[axis] >= bound : p[axis] <= bound; },
          [&](const Vec2& a, const Vec2& b) {
            const double t = (bound - a[axis]) / (b[axis] - a[axis]);
            return Vec2(a + t * (b - a));
          });
    }
    double area = 0;
    for (std::size_t i = 0; i < cur.size(); ++i) {
      const Vec2 a = cur[i], b = cur[(i + 1) % cur.size()];
      area += a.x() * b.y() - a.y() * b.x();
    }
    return std::abs(area) / 2;
  };
  double worst = 0, sum = 0, worst_plain = 0;
  int edge = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double a = clip_area(x, y);
      if (a <= 0 || a >= 1) continue;
      ++edge;
      const double e = std::abs(ref.at(x, y, 0) - a);
      worst = std::max(worst, e), sum += e;
      worst_plain = std::max(worst_plain, std::abs(plain.at(x, y, 0) - a));
    }
  REQUIRE(edge > 20);
  // Counting K x K points against an area: a straight edge through a pixel misses by at most
  // about one row of points (1/K) and, over many pixels, by much less on average.
  CHECK(worst < 1.0 / K);
  CHECK(sum / edge < 0.25 / K);
  CHECK(worst_plain > 0.4);  // one sample per pixel is off by up to 1
  s.samples = 4;
  CHECK_THROWS_AS(render({o}, kView, kProj, {}, s), ArgumentError);
  s.samples = 1, s.supersample = 65;
  CHECK_THROWS_AS(render({o}, kView, kProj, {}, s), ArgumentError);
  s.supersample = 1, s.samples = 3;
  CHECK_THROWS_AS(render({o}, kView, kProj, {}, s), ArgumentError);
}

TEST_CASE("More samples come nearer the supersampled reference at silhouettes",
          "[msaa][issue19][slow]") {
  // llvmpipe offers 4x only, so 2x and 8x are checked against the 16 x 16 reference: over the
  // pixels a silhouette crosses (where 1x and 4x differ), the RMSE falls with every doubling.
  const Scene scene = make_scene(read_spec_argument(R"({
    "camera": {"view": [{"translate": [0.2, 0.1, -3.0]}], "fovy": 40},
    "lights": [{"position": [3, 4, 2]}],
    "objects": [{"surface": {"type": "torus", "major_radius": 1, "minor_radius": 0.4},
                 "model": [{"rotate_x": -60}, {"rotate_z": 30}], "resolution": [100, 40],
                 "material": {"albedo": [0.8, 0.45, 0.25], "specular": 0.3, "shininess": 16}}],
    "settings": {"width": 160, "height": 120, "clear": [0.1, 0.1, 0.12, 1]}})"));
  RenderSettings s = scene.settings;
  const auto at = [&](int samples, int supersample) {
    s.samples = samples, s.supersample = supersample;
    return render(scene.world, scene.view, scene.projection(), s);
  };
  const Image one = at(1, 1), two = at(2, 1), four = at(4, 1), eight = at(8, 1), ref = at(1, 16);
  std::vector<bool> edge(160 * 120);
  int edges = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      bool d = false;
      for (int c = 0; c < 3; ++c) d = d || one.at(x, y, c) != four.at(x, y, c);
      edge[static_cast<std::size_t>(y * 160 + x)] = d;
      edges += d;
    }
  const auto rmse = [&](const Image& img) {
    double se = 0;
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 160; ++x)
        if (edge[static_cast<std::size_t>(y * 160 + x)])
          for (int c = 0; c < 3; ++c) se += std::pow(img.at(x, y, c) - ref.at(x, y, c), 2);
    return std::sqrt(se / (3.0 * edges));
  };
  REQUIRE(edges > 200);
  const double e1 = rmse(one), e2 = rmse(two), e4 = rmse(four), e8 = rmse(eight);
  INFO("RMSE over " << edges << " silhouette pixels: 1x " << e1 << ", 2x " << e2 << ", 4x " << e4
                    << ", 8x " << e8);
  CHECK(e2 < 0.8 * e1);
  CHECK(e4 < 0.8 * e2);
  CHECK(e8 < e4);
}
