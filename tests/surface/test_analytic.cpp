#include <array>
#include <cmath>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

namespace {

// |a − b| ≤ tol (|b| + scale): relative error with a per-point scale of that derivative order.
bool close(const Vec3& a, const Vec3& b, double tol, double scale) {
  return (a - b).norm() <= tol * (b.norm() + scale);
}

}  // namespace

TEST_CASE("Built-in surface derivatives match central differences", "[surface]") {
  for (const auto& spec : test::surface_specs()) {
    const SurfacePtr s = make_surface(spec.json);
    const Domain d = s->domain();
    const double hu = 1e-6 * d.u_extent(), hv = 1e-6 * d.v_extent();
    int checked = 0;
    for (const Vec2& q : test::random_points(60, 1234)) {
      const double u = q.x(), v = q.y();
      const SurfaceSample c = s->eval(u, v);
      const SurfaceSample up = s->eval(u + hu, v), um = s->eval(u - hu, v);
      const SurfaceSample vp = s->eval(u, v + hv), vm = s->eval(u, v - hv);
      const double s1 = c.p_u.norm() + c.p_v.norm();
      const double s2 = c.p_uu.norm() + c.p_uv.norm() + c.p_vv.norm() + s1;
      INFO(spec.name << " at (" << u << ", " << v << ")");
      CHECK(close((up.p - um.p) / (2 * hu), c.p_u, 1e-6, s1));
      CHECK(close((vp.p - vm.p) / (2 * hv), c.p_v, 1e-6, s1));
      CHECK(close((up.p_u - um.p_u) / (2 * hu), c.p_uu, 1e-4, s2));
      CHECK(close((vp.p_u - vm.p_u) / (2 * hv), c.p_uv, 1e-4, s2));
      CHECK(close((up.p_v - um.p_v) / (2 * hu), c.p_uv, 1e-4, s2));
      CHECK(close((vp.p_v - vm.p_v) / (2 * hv), c.p_vv, 1e-4, s2));
      // Second derivatives from p alone, independent of the first-derivative code.
      const double h2u = 1e-4 * d.u_extent(), h2v = 1e-4 * d.v_extent();
      const Vec3 fuu = (s->eval(u + h2u, v).p - 2 * c.p + s->eval(u - h2u, v).p) / (h2u * h2u);
      const Vec3 fvv = (s->eval(u, v + h2v).p - 2 * c.p + s->eval(u, v - h2v).p) / (h2v * h2v);
      CHECK(close(fuu, c.p_uu, 1e-4, s2));
      CHECK(close(fvv, c.p_vv, 1e-4, s2));
      ++checked;
    }
    CHECK(checked >= 50);
  }
}

namespace {

// The same formulas as src/surface/analytic.cpp, written once generically for autodiff.
template <class T>
std::array<T, 3> bezier_formula(const std::array<Vec3, 16>& P, T u, T v) {
  const auto bern = [](T t) {
    const T s = 1.0 - t;
    return std::array<T, 4>{s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t};
  };
  const auto bu = bern(u), bv = bern(v);
  std::array<T, 3> p{T(0.0), T(0.0), T(0.0)};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) p[c] = p[c] + bu[i] * bv[j] * P[4 * j + i][c];
  return p;
}

}  // namespace

TEST_CASE("Autodiff versions of the built-in formulas agree with the closed forms",
          "[surface][autodiff]") {
  using std::cos, std::sin;
  const double R = 1.5, r = 0.4, H = 2.0, c = 0.8, Rc = 0.7;
  std::vector<std::pair<SurfacePtr, SurfacePtr>> pairs;
  pairs.emplace_back(make_surface(R"({"type":"plane"})"), make_formula_surface([](auto u, auto v) {
                       return std::array{u, v, 0.0 * u};
                     }));
  pairs.emplace_back(make_surface(R"({"type":"sphere","radius":1.5})"),
                     make_formula_surface([=](auto u, auto v) {
                       const auto f = kTwoPi * u, t = kPi * v;
                       return std::array{R * (cos(f) * sin(t)), R * (sin(f) * sin(t)), R * -cos(t)};
                     }));
  pairs.emplace_back(make_surface(R"({"type":"torus","major_radius":1,"minor_radius":0.4})"),
                     make_formula_surface([=](auto u, auto v) {
                       const auto f = kTwoPi * u, q = kTwoPi * v;
                       const auto rho = 1.0 + r * cos(q);
                       return std::array{rho * cos(f), rho * sin(f), r * sin(q)};
                     }));
  pairs.emplace_back(make_surface(R"({"type":"cylinder","radius":0.7,"height":2})"),
                     make_formula_surface([=](auto u, auto v) {
                       const auto f = kTwoPi * u;
                       return std::array{Rc * cos(f), Rc * sin(f), H * v};
                     }));
  pairs.emplace_back(make_surface(R"({"type":"cone","radius":1,"height":1.5})"),
                     make_formula_surface([=](auto u, auto v) {
                       const auto f = kTwoPi * u, w = (1.0 - v) * 1.0;
                       return std::array{w * cos(f), w * sin(f), 1.5 * v};
                     }));
  pairs.emplace_back(make_surface(R"({"type":"paraboloid","curvature":0.8})"),
                     make_formula_surface([=](auto u, auto v) {
                       const auto x = 2.0 * u - 1.0, y = 2.0 * v - 1.0;
                       return std::array{x, y, c * (x * x + y * y)};
                     }));
  const std::array<Vec3, 16> P = [] {
    std::array<Vec3, 16> p;
    for (int k = 0; k < 16; ++k) p[k] = Vec3(k % 4, k / 4, 0.3 * std::sin(1.7 * k));
    return p;
  }();
  pairs.emplace_back(std::make_shared<BezierPatch>(P),
                     make_formula_surface([P](auto u, auto v) { return bezier_formula(P, u, v); }));
  const std::array<Vec2, 4> prof = {Vec2(0.5, 0), Vec2(1.2, 0.3), Vec2(0.8, 0.8), Vec2(0.4, 1.2)};
  pairs.emplace_back(
      std::make_shared<Revolution>(prof), make_formula_surface([prof](auto u, auto v) {
        const auto s = 1.0 - v;
        const std::array<decltype(s), 4> b{s * s * s, 3.0 * v * s * s, 3.0 * v * v * s, v * v * v};
        auto rr = b[0] * prof[0].x(), zz = b[0] * prof[0].y();
        for (int k = 1; k < 4; ++k) rr = rr + b[k] * prof[k].x(), zz = zz + b[k] * prof[k].y();
        const auto f = kTwoPi * u;
        return std::array{rr * cos(f), rr * sin(f), zz};
      }));
  for (const auto& [closed, ad] : pairs) {
    for (const Vec2& q : test::random_points(50, 99)) {
      const SurfaceSample a = closed->eval(q.x(), q.y()), b = ad->eval(q.x(), q.y());
      const double s =
          a.p.norm() + a.p_u.norm() + a.p_v.norm() + a.p_uu.norm() + a.p_uv.norm() + a.p_vv.norm();
      INFO(closed->type() << " at (" << q.x() << ", " << q.y() << ")");
      CHECK((a.p - b.p).norm() <= 1e-13 * s);
      CHECK((a.p_u - b.p_u).norm() <= 1e-13 * s);
      CHECK((a.p_v - b.p_v).norm() <= 1e-13 * s);
      CHECK((a.p_uu - b.p_uu).norm() <= 1e-13 * s);
      CHECK((a.p_uv - b.p_uv).norm() <= 1e-13 * s);
      CHECK((a.p_vv - b.p_vv).norm() <= 1e-13 * s);
    }
  }
}

TEST_CASE("Chunk evaluation agrees with scalar evaluation to a few ulp", "[surface][batch]") {
  for (const auto& spec : test::surface_specs()) {
    const SurfacePtr s = make_surface(spec.json);
    std::vector<double> u, v;
    for (const Vec2& q : test::random_points(150, 5)) u.push_back(q.x()), v.push_back(q.y());
    std::vector<SurfaceSample> batch(u.size());
    s->eval_batch(u, v, batch);
    for (std::size_t i = 0; i < u.size(); ++i) {
      const SurfaceSample a = s->eval(u[i], v[i]);
      const double scale = a.p.norm() + a.p_uu.norm() + a.p_vv.norm() + 1;
      INFO(spec.name);
      CHECK((a.p - batch[i].p).norm() <= 8e-16 * 8 * scale);
      CHECK((a.p_u - batch[i].p_u).norm() <= 8e-16 * 8 * scale * kTwoPi);
      CHECK((a.p_uu - batch[i].p_uu).norm() <= 8e-16 * 8 * scale * 40);
    }
  }
}

namespace {
bool same_bits(const SurfaceSample& a, const SurfaceSample& b) {
  return a.p == b.p && a.p_u == b.p_u && a.p_v == b.p_v && a.p_uu == b.p_uu && a.p_uv == b.p_uv &&
         a.p_vv == b.p_vv;
}
}  // namespace

TEST_CASE("Angles in turns: scalar and chunk paths give the same bits, and whole turns close",
          "[surface][batch][issue20]") {
  // sin 2πu and cos 2πu come from simd::sincos_turns in both paths, reduced exactly: u = 0 and
  // u = 1 give the same point (a seam that closes to the bit), a quarter turn is exact
  // (std::cos(2π · 0.25) is 6.1e−17, not 0), and scalar and chunk agree bit for bit.
  const std::vector<double> u = {0.0, 1.0, 0.25, 0.5, 0.375, 0.8125, 2.0, 0.3, 0.7};
  const std::vector<double> v = {0.25, 0.25, 0.0, 1.0, 0.5, 0.125, 0.25, 0.6, 0.45};
  for (const char* spec :
       {R"({"type":"torus","major_radius":1,"minor_radius":0.4})",
        R"({"type":"sphere","radius":1.5})", R"({"type":"cylinder","radius":0.5,"height":2})",
        R"({"type":"cone","radius":0.5,"height":2})"}) {
    const SurfacePtr s = make_surface(spec);
    INFO(spec);
    std::vector<SurfaceSample> batch(u.size());
    s->eval_batch(u, v, batch);
    for (std::size_t i = 0; i < u.size(); ++i) CHECK(same_bits(batch[i], s->eval(u[i], v[i])));
    CHECK(same_bits(batch[0], batch[1]));  // u = 0 and u = 1
    CHECK(same_bits(batch[0], batch[6]));  // and u = 2
  }
  const Torus t(1, 0.4);
  const SurfaceSample q = t.eval(0.25, 0.0);  // p = (0, R + r, 0) exactly
  CHECK(q.p == Vec3(0, 1.4, 0));
  CHECK(t.eval(0.5, 0.25).p == Vec3(-1, 0, 0.4));
}

TEST_CASE("Bad parameters are refused by the constructors", "[surface]") {
  CHECK_THROWS_AS(Sphere(-1), SpecError);
  CHECK_THROWS_AS(Sphere(0), SpecError);
  CHECK_THROWS_AS(Sphere(std::nan("")), SpecError);
  CHECK_THROWS_AS(Torus(1, 1), SpecError);
  CHECK_THROWS_AS(Torus(1, 2), SpecError);
  CHECK_THROWS_AS(Cone(1, -2), SpecError);
  CHECK_THROWS_AS(Cylinder(INFINITY, 1), SpecError);
  CHECK_NOTHROW(Torus(1, 0.999));
}
