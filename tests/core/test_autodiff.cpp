#include <cmath>

#include <catch2/catch.hpp>

#include "wrinkle/core/autodiff.hpp"
#include "wrinkle/core/math.hpp"

using wrinkle::autodiff::Jet;

namespace {
// f(u, v) = sin(u v) exp(u) / (1 + v²) + atan2(v, u) + sqrt(u) pow(v, 3): every rule at once.
template <class T>
T f(T u, T v) {
  using std::atan2, std::exp, std::pow, std::sin, std::sqrt;
  return sin(u * v) * exp(u) / (1.0 + v * v) + atan2(v, u) + sqrt(u) * pow(v, 3.0);
}
}  // namespace

TEST_CASE("Jet derivatives match central differences of the value", "[autodiff]") {
  const double u = 0.7, v = 0.4, h = 1e-5;
  const Jet j = f(Jet::variable(u, 0), Jet::variable(v, 1));
  REQUIRE(j.v == Approx(f(u, v)).epsilon(1e-15));
  CHECK(j.du == Approx((f(u + h, v) - f(u - h, v)) / (2 * h)).epsilon(1e-9));
  CHECK(j.dv == Approx((f(u, v + h) - f(u, v - h)) / (2 * h)).epsilon(1e-9));
  const auto fu = [&](double a, double b) {
    return f(Jet::variable(a, 0), Jet::variable(b, 1)).du;
  };
  const auto fv = [&](double a, double b) {
    return f(Jet::variable(a, 0), Jet::variable(b, 1)).dv;
  };
  CHECK(j.duu == Approx((fu(u + h, v) - fu(u - h, v)) / (2 * h)).epsilon(1e-8));
  CHECK(j.duv == Approx((fu(u, v + h) - fu(u, v - h)) / (2 * h)).epsilon(1e-8));
  CHECK(j.duv == Approx((fv(u + h, v) - fv(u - h, v)) / (2 * h)).epsilon(1e-8));
  CHECK(j.dvv == Approx((fv(u, v + h) - fv(u, v - h)) / (2 * h)).epsilon(1e-8));
}

TEST_CASE("Jet product rule is exact on a polynomial", "[autodiff]") {
  // p = u³ v² − 2 u v: p_uu = 6 u v², p_uv = 6 u² v − 2, p_vv = 2 u³.
  const double u = 1.25, v = -0.5;
  const Jet U = Jet::variable(u, 0), V = Jet::variable(v, 1);
  const Jet p = U * U * U * V * V - 2.0 * U * V;
  CHECK(p.duu == 6 * u * v * v);
  CHECK(p.duv == 6 * u * u * v - 2);
  CHECK(p.dvv == 2 * u * u * u);
}

TEST_CASE("angle_between keeps precision at tiny angles", "[math]") {
  const double t = 1e-12;
  const wrinkle::Vec3 a(1, 0, 0), b(std::cos(t), std::sin(t), 0);
  CHECK(wrinkle::angle_between(a, b) == Approx(t).epsilon(1e-12));
  CHECK(std::acos(a.dot(b)) != Approx(t).epsilon(1e-3));  // why acos is never used
}
