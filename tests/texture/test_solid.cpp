#include <cmath>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

TEST_CASE("Solid field gradients match central differences", "[solid]") {
  for (SolidKind k : {SolidKind::noise, SolidKind::fbm, SolidKind::turbulence, SolidKind::marble,
                      SolidKind::wood}) {
    SolidParams p;
    p.kind = k;
    p.noise.frequency = 2.5;
    p.noise.octaves = k == SolidKind::noise ? 1 : 3;
    p.noise.seed = 11;
    const SolidFieldPtr f = make_solid_field(p);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(-1.3, 1.3);
    int checked = 0;
    double range = 0;
    for (int i = 0; i < 300; ++i) {
      const Vec3 x(U(rng), U(rng), U(rng));
      const SolidSample s = f->eval(x);
      range = std::max(range, std::abs(s.value));
      // Turbulence has kinks where an octave crosses zero: plain central differences over
      // h = 1e-6, skipping points within reach of a kink. The smooth fields use Richardson's
      // (4 D(h) - D(2h)) / 3 over h = 1e-5, whose error is O(h^4): a plain central difference
      // errs by h^2/6 f''', up to 1e-8 at h = 1e-6 for wood's 8 rings (f''' ~ (2 pi 8)^3 / 2),
      // more than the tolerance below allows where the gradient is small.
      const bool kinks = k == SolidKind::turbulence || k == SolidKind::marble;
      const double h = kinks ? 1e-6 : 1e-5;
      const auto central = [&](int a, double step) {
        return (f->eval(x + step * Vec3::Unit(a)).value - f->eval(x - step * Vec3::Unit(a)).value) /
               (2 * step);
      };
      Vec3 fd;
      for (int a = 0; a < 3; ++a)
        fd[a] = kinks ? central(a, h) : (4 * central(a, h) - central(a, 2 * h)) / 3;
      if (kinks) {
        bool near_kink = false;
        for (int a = 0; a < 3 && !near_kink; ++a) {
          const double fwd = f->eval(x + h * Vec3::Unit(a)).value - s.value,
                       bwd = s.value - f->eval(x - h * Vec3::Unit(a)).value;
          near_kink = std::abs(fwd - bwd) > 1e-3 * (std::abs(fwd) + std::abs(bwd)) + 1e-12;
        }
        if (near_kink) continue;
      }
      INFO(f->type() << " at " << x.transpose());
      CHECK((fd - s.gradient).norm() <= 1e-7 * (s.gradient.norm() + 1e-3));
      ++checked;
    }
    CHECK(checked > 250);
    CHECK(range > 0.1);  // not a trivial field
  }
}

TEST_CASE("Checker alternates per cell and has no gradient", "[solid]") {
  SolidParams p;
  p.kind = SolidKind::checker;
  p.size = 0.5;
  const SolidFieldPtr f = make_solid_field(p);
  CHECK(f->eval(Vec3(0.1, 0.1, 0.1)).value == 0);
  CHECK(f->eval(Vec3(0.6, 0.1, 0.1)).value == 1);
  CHECK(f->eval(Vec3(-0.1, 0.1, 0.1)).value == 1);
  CHECK(f->eval(Vec3(0.6, 0.6, 0.1)).value == 0);
  CHECK(f->eval(Vec3(0.3, 0.2, 0.7)).gradient == Vec3::Zero());
  CHECK(solid_color(*f, Vec3(0.6, 0.1, 0.1), Vec3(1, 0, 0), Vec3(0, 0, 1)) == Vec3(0, 0, 1));
}

TEST_CASE("A solid bump is a T(p(u, v)) with the chain rule, bound per face", "[solid][normals]") {
  const auto bump = make_displacement(
      R"({"type":"sum","terms":[{"type":"solid","amplitude":0.03,"field":{"type":"fbm","frequency":2,"octaves":2,"seed":3}},
          {"type":"waves","amplitude":0.01,"fu":2,"fv":2}]})");
  for (const char* spec : {R"({"type":"sphere","radius":1.2})",
                           R"({"type":"torus","major_radius":1,"minor_radius":0.4})"}) {
    const SurfaceSet set = make_surface_set(spec);
    const DisplacementPtr d = set.bump_for_face(bump, 0);
    const double h = 1e-6;
    for (const Vec2& q : test::random_points(60, 53, 0.05, 0.95)) {
      const BumpSample b = d->eval(q.x(), q.y());
      CHECK(b.d_u == Approx((d->eval(q.x() + h, q.y()).d - d->eval(q.x() - h, q.y()).d) / (2 * h))
                         .margin(1e-8));
      CHECK(b.d_v == Approx((d->eval(q.x(), q.y() + h).d - d->eval(q.x(), q.y() - h).d) / (2 * h))
                         .margin(1e-8));
      // The exact normal of the solid-bumped surface against the finite-difference oracle.
      const Vec3 e = displaced_normal(set.face(0), *d, q.x(), q.y(), NormalMethod::exact);
      CHECK(angle_between(e, finite_difference_normal(set.face(0), *d, q.x(), q.y())) <= 1e-7);
    }
    const AccuracyReport r = accuracy_study(set, bump, 16);
    CHECK(r.slope == Approx(2).margin(0.05));
    CHECK(r.bound_violations == 0);
  }
  // Unbound, a solid bump refuses to guess its surface.
  const auto solid =
      make_displacement(R"({"type":"solid","amplitude":1,"field":{"type":"noise"}})");
  CHECK_THROWS_WITH(solid->eval(0.5, 0.5), Catch::Contains("bind"));
  CHECK_THROWS_WITH(
      make_displacement(R"({"type":"solid","amplitude":1,"field":{"type":"granite"}})"),
      Catch::Contains("bump.field.type"));
  CHECK_THROWS_WITH(
      make_displacement(R"({"type":"solid","amplitude":1,"field":{"type":"checker","size":-1}})"),
      Catch::Contains("bump.field.size"));
}

TEST_CASE("A seed gives the same noise with any standard library: golden values",
          "[solid][noise][issue15]") {
  // Issue 15.9: the 3-D gradients came from std::normal_distribution, whose values are the
  // library's own choice, and the 2-D ones from std::cos/std::sin. Both are now drawn from
  // std::mt19937 (fixed by the standard) with only IEEE-rounded arithmetic, so these values,
  // computed once here, hold everywhere. The tolerance (1e-13 relative) allows a different
  // summation order, nothing more: another gradient table moves every value at the 1e-1 level.
  const auto same = [](double got, double want) {
    return std::abs(got - want) <= 1e-13 * std::max(1.0, std::abs(want));
  };
  const DisplacementPtr n2 =
      make_displacement(R"({"type":"noise","amplitude":1,"frequency":3,"octaves":2,"seed":7})");
  const double golden2[3][5] = {
      {0.10, 0.20, 0.12433401400249953, 6.0885034791270751, -0.53783124896541512},
      {0.55, 0.31, -0.057005854649911883, 0.013151042133908053, 4.9197353001281741},
      {0.90, 0.77, 0.32372803556268509, -2.0427299211204408, -0.16993288442225918}};
  for (const auto& g : golden2) {
    const BumpSample b = n2->eval(g[0], g[1]);
    INFO("2-D noise at " << g[0] << ", " << g[1] << ": " << b.d << " " << b.d_u << " " << b.d_v);
    CHECK(same(b.d, g[2]));
    CHECK(same(b.d_u, g[3]));
    CHECK(same(b.d_v, g[4]));
  }
  SolidParams p;
  p.kind = SolidKind::fbm;
  p.noise.frequency = 2, p.noise.octaves = 3, p.noise.seed = 11;
  const SolidFieldPtr f = make_solid_field(p);
  const double golden3[3][7] = {{0.1, 0.2, 0.3, -0.40307416770497578, 0.62383531228308531,
                                 2.1751025427979203, -0.76826275835353552},
                                {-1.3, 0.7, 2.1, -0.20135709386275716, 0.56783064942352091,
                                 2.4874134050207304, -2.8703960166773497},
                                {5.5, -2.25, 0.125, -0.090919866563942991, -2.4489171237251499,
                                 1.2915650545906481, 0.16343495284269474}};
  for (const auto& g : golden3) {
    const SolidSample s = f->eval(Vec3(g[0], g[1], g[2]));
    INFO("fbm at " << g[0] << ", " << g[1] << ", " << g[2] << ": " << s.value << " "
                   << s.gradient.transpose());
    CHECK(same(s.value, g[3]));
    for (int k = 0; k < 3; ++k) CHECK(same(s.gradient[k], g[4 + k]));
  }
  // Different seeds give different fields (the seed is used).
  p.noise.seed = 12;
  CHECK(!same(make_solid_field(p)->eval(Vec3(0.1, 0.2, 0.3)).value, golden3[0][3]));
}
