// wrinkle/core/autodiff.hpp — second-order forward-mode automatic differentiation.
//
// Jet is a hyper-dual number over the two parameters (u, v): its value, gradient and
// Hessian. Evaluating a generic callable f(T u, T v) with T = Jet gives f, f_u, f_v, f_uu,
// f_uv, f_vv exact to rounding — no finite differences. The product and chain rules:
//   (ab)_u = a_u b + a b_u,  (ab)_uv = a_uv b + a_u b_v + a_v b_u + a b_uv
//   g(a)_u = g'(a) a_u,      g(a)_uv = g''(a) a_u a_v + g'(a) a_uv
//
// Why not Eigen's AutoDiffScalar: its expression templates make `auto x = 2 * u` an
// expression type that cannot be returned or combined freely, so a user callable written
// with `auto` fails to compile when nested for second derivatives. Jet is a plain value.
//
// Write callables generically (`[](auto u, auto v)`) with unqualified math calls after
// `using std::sin;` (etc.) so that the same code runs with double and with Jet.
#pragma once

#include <cmath>

namespace wrinkle {
inline namespace core {
namespace autodiff {

struct Jet {
  double v = 0, du = 0, dv = 0, duu = 0, duv = 0, dvv = 0;

  constexpr Jet() = default;
  constexpr Jet(double value) : v(value) {}  // NOLINT: constants promote implicitly
  constexpr Jet(double value, double d_u, double d_v, double d_uu, double d_uv, double d_vv)
      : v(value), du(d_u), dv(d_v), duu(d_uu), duv(d_uv), dvv(d_vv) {}

  /// The seed for parameter u (index 0) or v (index 1) at x.
  static constexpr Jet variable(double x, int index) {
    return index == 0 ? Jet(x, 1, 0, 0, 0, 0) : Jet(x, 0, 1, 0, 0, 0);
  }
  /// g(a) from g(a.v), g'(a.v), g''(a.v).
  constexpr Jet chain(double g, double g1, double g2) const {
    return {g,
            g1 * du,
            g1 * dv,
            g2 * du * du + g1 * duu,
            g2 * du * dv + g1 * duv,
            g2 * dv * dv + g1 * dvv};
  }
};

constexpr Jet operator+(const Jet& a) { return a; }
constexpr Jet operator-(const Jet& a) { return {-a.v, -a.du, -a.dv, -a.duu, -a.duv, -a.dvv}; }
constexpr Jet operator+(const Jet& a, const Jet& b) {
  return {a.v + b.v, a.du + b.du, a.dv + b.dv, a.duu + b.duu, a.duv + b.duv, a.dvv + b.dvv};
}
constexpr Jet operator-(const Jet& a, const Jet& b) {
  return {a.v - b.v, a.du - b.du, a.dv - b.dv, a.duu - b.duu, a.duv - b.duv, a.dvv - b.dvv};
}
constexpr Jet operator*(const Jet& a, const Jet& b) {
  return {a.v * b.v,
          a.du * b.v + a.v * b.du,
          a.dv * b.v + a.v * b.dv,
          a.duu * b.v + 2 * a.du * b.du + a.v * b.duu,
          a.duv * b.v + a.du * b.dv + a.dv * b.du + a.v * b.duv,
          a.dvv * b.v + 2 * a.dv * b.dv + a.v * b.dvv};
}
constexpr Jet operator*(const Jet& a, double s) {
  return {a.v * s, a.du * s, a.dv * s, a.duu * s, a.duv * s, a.dvv * s};
}
constexpr Jet operator*(double s, const Jet& a) { return a * s; }
constexpr Jet operator+(const Jet& a, double s) {
  return {a.v + s, a.du, a.dv, a.duu, a.duv, a.dvv};
}
constexpr Jet operator+(double s, const Jet& a) { return a + s; }
constexpr Jet operator-(const Jet& a, double s) { return a + (-s); }
constexpr Jet operator-(double s, const Jet& a) { return (-a) + s; }
constexpr Jet inverse(const Jet& a) {
  const double i = 1.0 / a.v;
  return a.chain(i, -i * i, 2 * i * i * i);
}
constexpr Jet operator/(const Jet& a, const Jet& b) { return a * inverse(b); }
constexpr Jet operator/(const Jet& a, double s) { return a * (1.0 / s); }
constexpr Jet operator/(double s, const Jet& a) { return s * inverse(a); }
inline Jet& operator+=(Jet& a, const Jet& b) { return a = a + b; }
inline Jet& operator-=(Jet& a, const Jet& b) { return a = a - b; }
inline Jet& operator*=(Jet& a, const Jet& b) { return a = a * b; }
inline Jet& operator/=(Jet& a, const Jet& b) { return a = a / b; }

// Comparisons look at values only, so branchy formulas work (piecewise definitions).
constexpr bool operator<(const Jet& a, const Jet& b) { return a.v < b.v; }
constexpr bool operator>(const Jet& a, const Jet& b) { return a.v > b.v; }
constexpr bool operator<=(const Jet& a, const Jet& b) { return a.v <= b.v; }
constexpr bool operator>=(const Jet& a, const Jet& b) { return a.v >= b.v; }

inline Jet sin(const Jet& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return a.chain(s, c, -s);
}
inline Jet cos(const Jet& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return a.chain(c, -s, -c);
}
inline Jet tan(const Jet& a) {
  const double t = std::tan(a.v), s2 = 1 + t * t;
  return a.chain(t, s2, 2 * t * s2);
}
inline Jet exp(const Jet& a) {
  const double e = std::exp(a.v);
  return a.chain(e, e, e);
}
inline Jet log(const Jet& a) { return a.chain(std::log(a.v), 1 / a.v, -1 / (a.v * a.v)); }
inline Jet sqrt(const Jet& a) {
  const double s = std::sqrt(a.v);
  return a.chain(s, 0.5 / s, -0.25 / (s * a.v));
}
inline Jet cbrt(const Jet& a) {
  const double c = std::cbrt(a.v);
  return a.chain(c, c / (3 * a.v), -2 * c / (9 * a.v * a.v));
}
inline Jet pow(const Jet& a, double p) {
  const double f = std::pow(a.v, p);
  return a.chain(f, p * std::pow(a.v, p - 1), p * (p - 1) * std::pow(a.v, p - 2));
}
inline Jet pow(const Jet& a, const Jet& b) { return exp(b * log(a)); }
inline Jet pow(double a, const Jet& b) { return exp(b * std::log(a)); }
inline Jet sinh(const Jet& a) {
  const double s = std::sinh(a.v), c = std::cosh(a.v);
  return a.chain(s, c, s);
}
inline Jet cosh(const Jet& a) {
  const double s = std::sinh(a.v), c = std::cosh(a.v);
  return a.chain(c, s, c);
}
inline Jet tanh(const Jet& a) {
  const double t = std::tanh(a.v), s2 = 1 - t * t;
  return a.chain(t, s2, -2 * t * s2);
}
inline Jet atan(const Jet& a) {
  const double q = 1 / (1 + a.v * a.v);
  return a.chain(std::atan(a.v), q, -2 * a.v * q * q);
}
inline Jet asin(const Jet& a) {
  const double q = 1 / std::sqrt(1 - a.v * a.v);
  return a.chain(std::asin(a.v), q, a.v * q * q * q);
}
inline Jet acos(const Jet& a) {
  const double q = 1 / std::sqrt(1 - a.v * a.v);
  return a.chain(std::acos(a.v), -q, -a.v * q * q * q);
}
inline Jet abs(const Jet& a) { return a.v < 0 ? -a : a; }
inline Jet fabs(const Jet& a) { return abs(a); }
/// atan2 with exact derivatives away from the origin: d atan2(y,x) = (x dy − y dx)/(x²+y²).
inline Jet atan2(const Jet& y, const Jet& x) {
  // θ_u = (x y_u − y x_u)/r² as a Jet of first-order pieces; its own first derivatives
  // are θ_uu and θ_uv (likewise θ_v), so the Hessian needs no second chain rule here.
  const Jet r2 = x * x + y * y;
  const Jet xu(x.du, x.duu, x.duv, 0, 0, 0), xv(x.dv, x.duv, x.dvv, 0, 0, 0);
  const Jet yu(y.du, y.duu, y.duv, 0, 0, 0), yv(y.dv, y.duv, y.dvv, 0, 0, 0);
  const Jet x1(x.v, x.du, x.dv, 0, 0, 0), y1(y.v, y.du, y.dv, 0, 0, 0);
  const Jet r1(r2.v, r2.du, r2.dv, 0, 0, 0);
  const Jet tu = (x1 * yu - y1 * xu) / r1, tv = (x1 * yv - y1 * xv) / r1;
  return {std::atan2(y.v, x.v), tu.v, tv.v, tu.du, tu.dv, tv.dv};
}
inline Jet hypot(const Jet& a, const Jet& b) { return sqrt(a * a + b * b); }

/// Value, gradient and Hessian of a scalar computed as a Jet (or a plain constant).
struct Derivatives2 {
  double f, f_u, f_v, f_uu, f_uv, f_vv;
};
constexpr Derivatives2 unpack(const Jet& j) { return {j.v, j.du, j.dv, j.duu, j.duv, j.dvv}; }

}  // namespace autodiff
}  // namespace core
}  // namespace wrinkle
