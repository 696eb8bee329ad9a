#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "test_common.hpp"
#include "wrinkle/raster/environment.hpp"
#include "wrinkle/raster/renderer.hpp"

using namespace wrinkle;

namespace {

// A smooth color of a direction: what a known environment shows.
Eigen::Vector4d sky(const Vec3& r) {
  const Vec3 d = r.normalized();
  return Eigen::Vector4d(0.5 + 0.4 * d.x(), 0.5 + 0.4 * d.y(), 0.5 + 0.4 * d.z(), 1);
}

Image lat_long_image(int w, int h) {
  Image img(w, h, 4);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const Eigen::Vector4d c = sky(lat_long_direction((i + 0.5) / w, (j + 0.5) / h));
      for (int k = 0; k < 4; ++k) img.at(i, j, k) = static_cast<float>(c[k]);
    }
  return img;
}

// Each texel holds (face, i, j) so that lookups can be traced.
CubeMap labelled_cube(int n) {
  std::array<Image, 6> faces;
  for (int f = 0; f < 6; ++f) {
    faces[static_cast<std::size_t>(f)] = Image(n, n, 4);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector4d c = sky(cube_direction(f, (i + 0.5) / n, (j + 0.5) / n));
        for (int k = 0; k < 4; ++k)
          faces[static_cast<std::size_t>(f)].at(i, j, k) = static_cast<float>(c[k]);
      }
  }
  return CubeMap(std::move(faces));
}

}  // namespace

TEST_CASE("Cube-map axis and edge directions follow the GL table", "[environment]") {
  // Axes: the face of the axis, (s, t) = (1/2, 1/2).
  const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const CubeCoord c = cube_face(axes[f]);
    CHECK(c.face == f);
    CHECK(c.s == 0.5);
    CHECK(c.t == 0.5);
  }
  // Off-axis directions against the table written out: (face, sc, tc, ma).
  struct Row {
    Vec3 r;
    int face;
    double s, t;
  };
  const double a = 0.3, b = -0.6;
  const Row rows[] = {
      {{1, b, a}, 0, 0.5 * (-a + 1), 0.5 * (-b + 1)},
      {{-1, b, a}, 1, 0.5 * (a + 1), 0.5 * (-b + 1)},
      {{a, 1, b}, 2, 0.5 * (a + 1), 0.5 * (b + 1)},
      {{a, -1, b}, 3, 0.5 * (a + 1), 0.5 * (-b + 1)},
      {{a, b, 1}, 4, 0.5 * (a + 1), 0.5 * (-b + 1)},
      {{a, b, -1}, 5, 0.5 * (-a + 1), 0.5 * (-b + 1)},
  };
  for (const Row& w : rows) {
    for (double scale : {1.0, 2.5}) {
      const CubeCoord c = cube_face(scale * w.r);
      CHECK(c.face == w.face);
      CHECK(c.s == Approx(w.s).margin(1e-15));
      CHECK(c.t == Approx(w.t).margin(1e-15));
    }
    // cube_direction inverts it.
    const Vec3 d = cube_direction(w.face, w.s, w.t);
    CHECK((d - w.r).norm() < 1e-15);
  }
  // Edge directions: both faces that share the edge give the same point of the cube.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 200; ++k) {
    Vec3 r(U(rng), U(rng), U(rng));
    const int i = k % 3, j = (k / 3) % 3 == i ? (i + 1) % 3 : (k / 3) % 3;
    r[i] = r[i] < 0 ? -1 : 1, r[j] = r[j] < 0 ? -1 : 1;  // on an edge (or corner) of the cube
    const CubeCoord c = cube_face(r);
    CHECK((cube_direction(c.face, c.s, c.t) - r).norm() < 1e-14);
    CHECK(std::max(std::abs(c.s - 0.5), std::abs(c.t - 0.5)) ==
          Approx(0.5).margin(1e-15));  // on the face's border
  }
}

TEST_CASE("Seamless cube-map filtering is continuous across every edge and corner",
          "[environment]") {
  // Walk great circles that cross every edge (and pass next to the corners) in small steps; the
  // sampled color must change by at most (largest texel-to-texel difference) · (step / texel).
  const int n = 16;
  const CubeMap cube = labelled_cube(n);
  double texel_jump =
      0;  // the largest difference of neighboring texel centers' colors: ~0.4 · (2/n) · √2
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i)
        texel_jump =
            std::max({texel_jump, (cube.face(f).texel(i + 1, j) - cube.face(f).texel(i, j)).norm(),
                      (cube.face(f).texel(i, j + 1) - cube.face(f).texel(i, j)).norm()});
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0, 1);
  const int steps = 20000;  // about 50 steps per texel around a great circle of 4 · 16 texels
  double worst = 0;
  int face_changes = 0;
  for (int c = 0; c < 40; ++c) {
    const Vec3 a = Vec3(N(rng), N(rng), N(rng)).normalized();
    const Vec3 b = (Vec3(N(rng), N(rng), N(rng)).cross(a)).normalized();
    Vec3 prev_dir = a;
    Eigen::Vector4d prev = cube.sample(a);
    int prev_face = cube_face(a).face;
    for (int k = 1; k <= steps; ++k) {
      const double t = kTwoPi * k / steps;
      const Vec3 d = std::cos(t) * a + std::sin(t) * b;
      const Eigen::Vector4d col = cube.sample(d);
      const int face = cube_face(d).face;
      face_changes += face != prev_face;
      // The step is at most 2π/steps rad; near an edge a texel spans ≥ (2/n)/√3·(1/√3)… rad, so
      // the color may move by at most texel_jump per (π/2/n/3) rad: a bound with margin 1.5.
      const double allowed = 1.5 * texel_jump * (kTwoPi / steps) / (kPi / 2 / n / 3);
      worst = std::max(worst, (col - prev).norm() / allowed);
      prev = col, prev_face = face, prev_dir = d;
    }
  }
  CHECK(face_changes > 100);
  CHECK(worst < 1);
  // At an edge both faces give the same value; at a corner, all three.
  for (int f = 0; f < 6; ++f)
    for (double s : {0.0, 0.3, 1.0}) {
      const Vec3 d = cube_direction(f, s, 1.0);  // the face's t = 1 edge
      const Vec3 inside = cube_direction(f, s, 1.0 - 1e-9), beyond = d + (d - inside);
      CHECK((cube.sample(inside) - cube.sample(beyond)).norm() < 1e-6);
    }
  const Vec3 corner(1, 1, 1);
  const Eigen::Vector4d c0 = cube.sample(corner + Vec3(1e-9, 0, 0)),
                        c1 = cube.sample(corner + Vec3(0, 1e-9, 0)),
                        c2 = cube.sample(corner + Vec3(0, 0, 1e-9));
  CHECK((c0 - c1).norm() < 1e-6);
  CHECK((c0 - c2).norm() < 1e-6);
  // And the filter reproduces a smooth field between texel centers to second order.
  double err = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 d(N(rng), N(rng), N(rng));
    err = std::max(err, (cube.sample(d) - sky(d)).norm());
  }
  CHECK(err < 0.02);
}

TEST_CASE("Sphere-map and lat-long lookups equal their formulas", "[environment]") {
  std::mt19937 rng(2);
  std::normal_distribution<double> N(0, 1);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 r = Vec3(N(rng), N(rng), N(rng)).normalized();
    const double m = 2 * std::sqrt(r.x() * r.x() + r.y() * r.y() + (r.z() + 1) * (r.z() + 1));
    const Vec2 st = sphere_map_st(r);
    CHECK(st.x() == Approx(r.x() / m + 0.5).margin(1e-15));
    CHECK(st.y() == Approx(r.y() / m + 0.5).margin(1e-15));
    CHECK((st - Vec2(0.5, 0.5)).norm() <= 0.5 + 1e-15);  // inside the map's disc
    const Vec2 ll = lat_long_st(r);
    double s = std::atan2(r.y(), r.x()) / kTwoPi;
    if (s < 0) s += 1;
    CHECK(ll.x() == Approx(s).margin(1e-15));
    CHECK(ll.y() == Approx(std::acos(-r.z()) / kPi).margin(1e-15));
    CHECK((lat_long_direction(ll.x(), ll.y()) - r).norm() < 1e-12);
  }
  // The sphere map's center looks straight back at the viewer; its rim straight away.
  CHECK((sphere_map_st(Vec3(0, 0, 1)) - Vec2(0.5, 0.5)).norm() == 0);
  const Image img = lat_long_image(64, 32);
  const LatLongMap ll(img);
  EnvironmentQuery q;
  q.world_direction = Vec3(0.3, -0.4, 0.5);
  const Vec2 st = lat_long_st(q.world_direction);
  CHECK((ll.lookup(q) -
         ll.texture().sample(st.x(), st.y(), {Wrap::repeat, Wrap::clamp_to_edge, Filter::bilinear}))
            .norm() == 0);
}

TEST_CASE("A lat-long-mapped unit sphere shows at (u, v) the color seen in the direction n(u, v)",
          "[environment]") {
  // docs/MATH.md §5: lat_long_st(n(u, v)) = (u, v) on the sphere's own parametrization.
  const SurfacePtr sphere = make_surface(R"({"type":"sphere","radius":1})");
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(0.001, 0.999);
  for (int k = 0; k < 1000; ++k) {
    const double u = U(rng), v = U(rng);
    const Vec2 st = lat_long_st(sphere->frame(u, v).n);
    CHECK(st.x() == Approx(u).margin(1e-12));
    CHECK(st.y() == Approx(v).margin(1e-12));
  }
}

TEST_CASE("A cube map captured at the center of a lat-long environment reproduces it",
          "[environment]") {
  World w;
  w.environment = std::make_shared<LatLongMap>(lat_long_image(256, 128));
  RenderSettings s;
  s.background_environment = true;
  s.threads = 2;
  const CubeMap cube = capture_cube_map(w, Mat4::Identity(), Vec3(0.2, -0.1, 0.3), 32, s);
  std::mt19937 rng(4);
  std::normal_distribution<double> N(0, 1);
  double worst = 0;
  EnvironmentQuery q;
  for (int k = 0; k < 2000; ++k) {
    q.world_direction = Vec3(N(rng), N(rng), N(rng)).normalized();
    worst = std::max(worst, (cube.sample(q.world_direction) - w.environment->lookup(q)).norm());
  }
  // Two bilinear resamplings of a field with gradient 0.4·√3 per radian over texels of
  // ≤ (π/2)/32 rad: the error is second order, a few 1e-3.
  CHECK(worst < 5e-3);
  // And each face's center texel looks along its axis.
  for (int f = 0; f < 6; ++f) {
    q.world_direction = cube_direction(f, 0.5, 0.5);
    CHECK((cube.sample(q.world_direction) - sky(q.world_direction)).norm() < 2e-3);
  }
}

TEST_CASE("Box projection sends the reflection to where the ray leaves the box", "[environment]") {
  const CubeMap plain = labelled_cube(8);
  std::array<Image, 6> faces;
  for (int f = 0; f < 6; ++f) faces[static_cast<std::size_t>(f)] = plain.face(f);
  const BoxProjection box{Vec3(-2, -3, -1), Vec3(4, 3, 2), Vec3(0.5, 0, 0.5)};
  const CubeMap projected(faces, box);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> U(-0.9, 0.9);
  std::normal_distribution<double> N(0, 1);
  for (int k = 0; k < 500; ++k) {
    const Vec3 p(1 + 2.9 * U(rng), 2.9 * U(rng), 0.5 + 1.4 * U(rng));
    const Vec3 r = Vec3(N(rng), N(rng), N(rng)).normalized();
    // Ray-trace the box: the smallest positive t at which a coordinate reaches a wall.
    double t = INFINITY;
    for (int a = 0; a < 3; ++a)
      for (double wall : {box.lo[a], box.hi[a]}) {
        const double ta = (wall - p[a]) / r[a];
        if (ta > 0) t = std::min(t, ta);
      }
    const Vec3 hit = p + t * r;
    const Vec3 d = projected.lookup_direction(p, r);
    CHECK((d.normalized() - (hit - box.center).normalized()).norm() < 1e-12);
    // From the capture center itself the correction changes nothing.
    CHECK((projected.lookup_direction(box.center, r).normalized() - r).norm() < 1e-12);
  }
  CHECK_THROWS_WITH(CubeMap(faces, BoxProjection{Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 0.5, 0.5)}),
                    Catch::Contains("inside the projection box"));
  faces[3] = Image(8, 9, 4);
  CHECK_THROWS_WITH(CubeMap(faces), Catch::Contains("face 3 must be square"));
}

TEST_CASE("The unfolded cross puts neighboring faces edge to edge", "[environment]") {
  const int n = 8;
  const CubeMap cube = labelled_cube(n);
  const Image u = cube.unfolded();
  CHECK(u.width() == 4 * n);
  CHECK(u.height() == 3 * n);
  // Across the middle row, adjacent texels of neighboring faces look in nearby directions:
  // the color difference is that of neighboring texels, never of opposite sides.
  const int y = 3 * n / 2;
  double worst = 0;
  for (int x = 0; x + 1 < 4 * n; ++x) {
    Eigen::Vector4d a, b;
    for (int k = 0; k < 4; ++k) a[k] = u.at(x, y, k), b[k] = u.at(x + 1, y, k);
    worst = std::max(worst, (a - b).norm());
  }
  CHECK(worst < 0.2);
}

TEST_CASE("Glossy lookups average the Phong lobe around r", "[environment]") {
  // For an environment linear in the direction, the lobe mean is linear in the lobe's mean
  // direction E[d] = E[cos θ] r, E[cos θ] = (g + 1)/(g + 2) for a cos^g lobe.
  struct Linear final : Environment {
    Eigen::Vector4d lookup(const EnvironmentQuery& q) const override {
      return sky(q.world_direction);
    }
  } env;
  std::mt19937 rng(12);
  std::normal_distribution<double> N(0, 1);
  for (double g : {1.0, 8.0, 64.0}) {
    double worst = 0;
    for (int k = 0; k < 200; ++k) {
      EnvironmentQuery q;
      q.world_direction = Vec3(N(rng), N(rng), N(rng)).normalized();
      const Eigen::Vector4d got = glossy_lookup(env, q, g, 256);
      const Vec3 expect = Vec3::Constant(0.5) + 0.4 * (g + 1) / (g + 2) * q.world_direction;
      worst = std::max(worst, (got.head<3>() - expect).norm());
    }
    INFO("gloss " << g);
    CHECK(worst < 2e-3);
  }
  // Gloss 0 is the mirror lookup itself; a very tight lobe approaches it.
  EnvironmentQuery q;
  q.world_direction = Vec3(0.2, 0.3, -0.9).normalized();
  CHECK((glossy_lookup(env, q, 0) - env.lookup(q)).norm() == 0);
  // The lobe's width is ~sqrt(2/g) = 1.4e-3 rad; 32 fixed samples leave ~1 % of it unbalanced.
  CHECK((glossy_lookup(env, q, 1e6) - env.lookup(q)).norm() < 1e-4);
  CHECK((glossy_lookup(env, q, 10) - env.lookup(q)).norm() > 1e-2);
}
