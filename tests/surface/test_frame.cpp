#include <cmath>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

TEST_CASE("Sphere: K = 1/R², |H| = 1/R, n = p/R", "[frame]") {
  const double R = 1.5;
  const Sphere s(R);
  for (const Vec2& q : test::random_points(50, 11)) {
    const SurfaceSample x = s.eval(q.x(), q.y());
    const SurfaceFrame f = compute_frame(x);
    REQUIRE_FALSE(f.degenerate);
    CHECK(f.K == Approx(1 / (R * R)).epsilon(1e-12));
    CHECK(std::abs(f.H) == Approx(1 / R).epsilon(1e-12));
    CHECK(f.H < 0);  // outward normal, docs/MATH.md sign convention
    CHECK((f.n - x.p / R).norm() < 1e-14);
    CHECK(f.k1 == Approx(-1 / R).epsilon(1e-7));  // umbilic: sqrt(H² − K) ≈ 0 amplifies rounding
    CHECK((f.J * f.J - (f.E * f.G - f.F * f.F)) == Approx(0).margin(1e-12 * f.E * f.G));
  }
}

TEST_CASE("Torus: K = cos ψ / (r (R + r cos ψ))", "[frame]") {
  const double R = 1, r = 0.4;
  const Torus t(R, r);
  for (const Vec2& q : test::random_points(50, 12)) {
    const double psi = kTwoPi * q.y();
    const SurfaceFrame f = compute_frame(t.eval(q.x(), q.y()));
    const double K = std::cos(psi) / (r * (R + r * std::cos(psi)));
    CHECK(f.K == Approx(K).margin(1e-12));
    // Principal curvatures: −1/r across the tube, −cos ψ/(R + r cos ψ) around the axis.
    const double ka = -1 / r, kb = -std::cos(psi) / (R + r * std::cos(psi));
    CHECK(f.k1 == Approx(std::max(ka, kb)).margin(1e-10));
    CHECK(f.k2 == Approx(std::min(ka, kb)).margin(1e-10));
    CHECK(std::abs(f.dir1.dot(f.n)) < 1e-12);
    CHECK(std::abs(f.dir1.dot(f.dir2)) < 1e-12);
  }
}

TEST_CASE("Cylinder K = 0 and plane K = H = 0", "[frame]") {
  const Cylinder c(0.7, 2);
  const Plane p;
  for (const Vec2& q : test::random_points(50, 13)) {
    const SurfaceFrame fc = compute_frame(c.eval(q.x(), q.y()));
    CHECK(fc.K == Approx(0).margin(1e-14));
    CHECK(fc.H == Approx(-1 / (2 * 0.7)).epsilon(1e-13));
    const SurfaceFrame fp = compute_frame(p.eval(q.x(), q.y()));
    CHECK(fp.K == 0);
    CHECK(fp.H == 0);
    CHECK(fp.n == Vec3::UnitZ());
  }
}

TEST_CASE("Weingarten n_u, n_v match central differences of n", "[frame]") {
  for (const auto& spec : test::surface_specs()) {
    const SurfacePtr s = make_surface(spec.json);
    const double h = 1e-6;
    for (const Vec2& q : test::random_points(50, 14, 0.05, 0.95)) {
      const double u = q.x(), v = q.y();
      const SurfaceFrame f = compute_frame(s->eval(u, v));
      const Vec3 nu =
          (compute_frame(s->eval(u + h, v)).n - compute_frame(s->eval(u - h, v)).n) / (2 * h);
      const Vec3 nv =
          (compute_frame(s->eval(u, v + h)).n - compute_frame(s->eval(u, v - h)).n) / (2 * h);
      const double scale = f.n_u.norm() + f.n_v.norm() + 1e-3;
      INFO(spec.name << " at (" << u << ", " << v << ")");
      CHECK((nu - f.n_u).norm() <= 1e-6 * scale);
      CHECK((nv - f.n_v).norm() <= 1e-6 * scale);
      CHECK(std::abs(f.n_u.dot(f.n)) <= 1e-12 * scale);  // n_u is tangent
    }
  }
}

TEST_CASE("Degenerate points have finite unit limit normals and are flagged",
          "[frame][degenerate]") {
  const Sphere sphere(2);
  const Cone cone(1, 1.5);
  for (double u : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    const SurfaceFrame south = sphere.frame(u, 0), north = sphere.frame(u, 1);
    CHECK(south.degenerate);
    CHECK(north.degenerate);
    CHECK((south.n - Vec3(0, 0, -1)).norm() < 1e-10);  // outward at both poles
    CHECK((north.n - Vec3(0, 0, 1)).norm() < 1e-10);
    CHECK(north.K == Approx(0.25).epsilon(1e-6));  // the limit of K = 1/R²
    // The pure per-sample frame gives the one-sided Taylor limit, also finite and flagged.
    const SurfaceFrame raw = compute_frame(sphere.eval(u, 0));
    CHECK(raw.degenerate);
    CHECK(raw.n.allFinite());
    CHECK(raw.n.norm() == Approx(1).epsilon(1e-14));
    // Cone apex: the limit along v is the normal of the generator at φ = 2πu.
    const SurfaceFrame apex = cone.frame(u, 1);
    CHECK(apex.degenerate);
    const double phi = kTwoPi * u;
    const Vec3 expect = Vec3(1.5 * std::cos(phi), 1.5 * std::sin(phi), 1).normalized();
    CHECK((apex.n - expect).norm() < 1e-10);
  }
  // A Bézier patch with its u = 0 edge collapsed to a point: the limit is taken along u.
  std::array<Vec3, 16> P;
  for (int k = 0; k < 16; ++k) {
    const int i = k % 4, j = k / 4;
    P[k] = i == 0 ? Vec3(0, 0, 0) : Vec3(i, j - 1.5, 0.1 * i * j);
  }
  const BezierPatch fan(P);
  for (double v : {0.1, 0.5, 0.9}) {
    const SurfaceFrame f = fan.frame(0, v);
    CHECK(f.degenerate);
    CHECK(f.n.allFinite());
    CHECK(f.n.norm() == Approx(1).epsilon(1e-12));
    CHECK(angle_between(f.n, fan.frame(1e-4, v).n) < 1e-3);  // continuous with the interior
  }
}
