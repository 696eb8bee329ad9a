#include <cmath>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

TEST_CASE("Displacement derivatives match central differences", "[bump]") {
  std::vector<DisplacementPtr> bumps;
  for (const auto& b : test::bump_specs()) bumps.push_back(make_displacement(b.json));
  bumps.push_back(
      make_displacement(R"({"type":"noise","amplitude":1,"frequency":2.5,"octaves":5,"seed":3})"));
  bumps.push_back(
      make_displacement(R"({"type":"sum","terms":[{"type":"waves","amplitude":0.1,"fu":1,"fv":2},
      {"type":"scale","factor":-3,"bump":{"type":"gaussian","amplitude":1,"u0":0.2,"v0":0.7,"sigma":0.3}}]})"));
  bumps.push_back(make_formula_displacement([](auto u, auto v) {
    using std::exp, std::sin;
    return 0.02 * sin(9.0 * u) * exp(v) + 0.1 * u * v * v;
  }));
  const double h = 1e-6;
  for (const auto& b : bumps) {
    for (const Vec2& q : test::random_points(200, 21, 0.0, 1.0)) {
      const BumpSample s = b->eval(q.x(), q.y());
      const double fu = (b->eval(q.x() + h, q.y()).d - b->eval(q.x() - h, q.y()).d) / (2 * h);
      const double fv = (b->eval(q.x(), q.y() + h).d - b->eval(q.x(), q.y() - h).d) / (2 * h);
      const double scale = std::abs(s.d_u) + std::abs(s.d_v) + 1e-3;
      INFO(b->type() << " at (" << q.x() << ", " << q.y() << ")");
      CHECK(std::abs(fu - s.d_u) <= 1e-7 * scale);
      CHECK(std::abs(fv - s.d_v) <= 1e-7 * scale);
    }
  }
}

TEST_CASE("Noise is seeded, reproducible, tiles at whole frequencies, and is not trivial",
          "[bump][noise]") {
  const auto a =
      make_displacement(R"({"type":"noise","amplitude":1,"frequency":4,"octaves":3,"seed":1})");
  const auto a2 =
      make_displacement(R"({"type":"noise","amplitude":1,"frequency":4,"octaves":3,"seed":1})");
  const auto b =
      make_displacement(R"({"type":"noise","amplitude":1,"frequency":4,"octaves":3,"seed":2})");
  double diff = 0, range = 0;
  for (const Vec2& q : test::random_points(100, 3, 0, 1)) {
    CHECK(a->eval(q.x(), q.y()).d == a2->eval(q.x(), q.y()).d);
    diff = std::max(diff, std::abs(a->eval(q.x(), q.y()).d - b->eval(q.x(), q.y()).d));
    range = std::max(range, std::abs(a->eval(q.x(), q.y()).d));
    // Tiling: values and derivatives equal across u = 0 ~ 1 and v = 0 ~ 1.
    const BumpSample l = a->eval(0, q.y()), r = a->eval(1, q.y());
    CHECK(l.d == Approx(r.d).margin(1e-12));
    CHECK(l.d_u == Approx(r.d_u).margin(1e-10));
    const BumpSample bot = a->eval(q.x(), 0), top = a->eval(q.x(), 1);
    CHECK(bot.d_v == Approx(top.d_v).margin(1e-10));
  }
  CHECK(diff > 0.1);   // another seed, another field
  CHECK(range > 0.2);  // not identically ~0
}

TEST_CASE("Chunk evaluation of bumps agrees with scalar evaluation", "[bump][batch]") {
  for (const auto& spec : test::bump_specs()) {
    const auto b = make_displacement(spec.json);
    std::vector<double> u, v;
    for (const Vec2& q : test::random_points(130, 8)) u.push_back(q.x()), v.push_back(q.y());
    std::vector<BumpSample> out(u.size());
    b->eval_batch(u, v, out);
    for (std::size_t i = 0; i < u.size(); ++i) {
      const BumpSample s = b->eval(u[i], v[i]);
      CHECK(out[i].d == Approx(s.d).margin(1e-16));
      CHECK(out[i].d_u == Approx(s.d_u).margin(1e-14));
      CHECK(out[i].d_v == Approx(s.d_v).margin(1e-14));
    }
  }
}

TEST_CASE("Waves repeat exactly from one whole cycle to the next, scalar and batch alike",
          "[bump][batch][issue20]") {
  // The phase f·u is taken in turns and reduced exactly by simd::sincos_turns (issue 20). With
  // dyadic u and whole frequencies f·u is exact, so u and u + k give the same reduced turn to
  // the bit: the batch at u + 1000 equals the scalar path at u. (Before issue 20,
  // sin((2π f) u) carried the rounding of the product, 1000 f cycles away.)
  const auto b = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":20,"fv":7})");
  const std::vector<double> base = {0.0, 0.125, 0.375, 0.5, 0.8125, 0.96875};
  std::vector<double> u, v;
  for (const double x : base)
    for (const double k : {0.0, 1.0, -3.0, 1000.0}) u.push_back(x + k), v.push_back(x - k);
  std::vector<BumpSample> out(u.size());
  b->eval_batch(u, v, out);
  for (std::size_t i = 0; i < u.size(); ++i) {
    const BumpSample s = b->eval(base[i / 4], base[i / 4]);
    CHECK(out[i].d == s.d);
    CHECK(out[i].d_u == s.d_u);
    CHECK(out[i].d_v == s.d_v);
    const BumpSample t = b->eval(u[i], v[i]);
    CHECK(t.d == s.d);
    CHECK(t.d_u == s.d_u);
  }
}
