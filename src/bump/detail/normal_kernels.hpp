// bump/detail: the per-point arithmetic of the displaced normals and the first-order error
// bound, next to bump/normals.hpp whose formulas they compute (docs/MATH.md §3):
//   exact            normalize(p'_u × p'_v), p'_u = p_u + d_u n + d n_u  (exact_cross)
//   first_order      Blinn: normalize(n + (d_u (n × p_v) − d_v (n × p_u)) / J)
//   surface_gradient Mikkelsen: normalize(n − ∇_S d)
//   bound            tan θ = sqrt(|δ|² + |g × δ|²) / (1 + |g|² + g·δ), δ = d A⁻¹ W g
// Branch-free and shared by the scalar and the vectorized paths, so both round alike.
#pragma once

#include <cmath>
#include <limits>

#include "../../surface/detail/frame_kernel.hpp"

namespace wrinkle::kernel {

/// p'_u × p'_v with p'_u = a + d_u n, p'_v = b + d_v n (a = p_u + d n_u, b = p_v + d n_v),
/// expanded as a × b + d_u (n × b) − d_v (n × a): the d_u d_v (n × n) term is zero and is
/// not formed. Crossing p'_u and p'_v as they stand would cancel it numerically, and for
/// steep bumps (|d_u| ≫ |p_u|) a and b drown in d_u n: the cross product then lost all its
/// digits (found by the robustness test at slopes of 1e26).
inline D3 exact_cross(const Frame& f, D3 pu, D3 pv, double d, double du, double dv) {
  const D3 a = pu + d * f.n_u, b = pv + d * f.n_v;
  return (cross(a, b) + du * cross(f.n, b)) - dv * cross(f.n, a);
}

/// normalize(p'_u × p'_v), and in `ok` whether it exists: where the displaced surface is itself
/// singular (p'_u × p'_v = 0) or the cross product is not finite there is no normal, and callers
/// fall back (displaced_normal). (Two compares on |p'_u × p'_v|², where testing the normalized
/// result took five flops and a compare, 2 % of an exact normal.)
inline D3 exact(const Frame& f, D3 pu, D3 pv, double d, double du, double dv, bool& ok) {
  const D3 c = exact_cross(f, pu, pv, d, du, dv);
  const double len2 = dot(c, c);
  ok = (len2 > 0) & (len2 <= std::numeric_limits<double>::max());
  const double inv = 1.0 / std::sqrt(len2);
  return {c.x * inv, c.y * inv, c.z * inv};
}

/// Blinn: normalize(n + (d_u (n × p_v) − d_v (n × p_u)) / J).
inline D3 first_order(const Frame& f, D3 pu, D3 pv, double du, double dv) {
  const double J = f.degenerate ? 1.0 : f.J;
  const D3 t = du * cross(f.n, pv) - dv * cross(f.n, pu);
  return normalize(f.n + (1.0 / J) * t);
}

/// The surface gradient ∇_S d = [p_u p_v] I⁻¹ (d_u, d_v)ᵀ, with coefficients (a, b).
inline D3 surface_gradient(const Frame& f, D3 pu, D3 pv, double du, double dv, double& a,
                           double& b) {
  const double J = f.degenerate ? 1.0 : f.J, inv = 1.0 / (J * J);
  a = (f.G * du - f.F * dv) * inv;
  b = (f.E * dv - f.F * du) * inv;
  return a * pu + b * pv;
}

/// Mikkelsen: normalize(n − ∇_S d).
inline D3 surface_gradient_normal(const Frame& f, D3 pu, D3 pv, double du, double dv) {
  double a, b;
  return normalize(f.n - surface_gradient(f, pu, pv, du, dv, a, b));
}

/// The course's printed formula n + d_u n × p_v + d_v n × p_u (wrong sign, no 1/J).
inline D3 course_printed(const Frame& f, D3 pu, D3 pv, double du, double dv) {
  return normalize((f.n + du * cross(f.n, pv)) + dv * cross(f.n, pu));
}

/// Rounding allowance of the bound: the measured angle between two computed unit
/// normals carries a few ulp of error even where the true difference is 0.
inline constexpr double kBoundRoundoff = 2e-15;

/// Relative allowance of the bound: both computed normals, and the bound itself, carry
/// rounding relative to the angle (measured: under 1e-13 of it on the robustness test's
/// steepest bumps and near poles, where |g| reaches 1e6); 1e-10 keeps the bound a bound there
/// at no visible cost in tightness.
inline constexpr double kBoundRelative = 1e-10;

/// Upper bound on ∠(first-order, exact); see bump/normals.hpp for the derivation.
/// tan ∠ = sqrt(|δ|² + |g × δ|²) / (1 + |g|² + g·δ),  δ = d A⁻¹ W g,  A = I − d W,
/// with A⁻¹ W g = ((1 − d tr W) W g + d W² g) / det A by Cayley–Hamilton on the tangent plane.
inline double first_order_error_bound(const Frame& f, D3 pu, D3 pv, double d, double du,
                                      double dv) {
  double a, b;
  const D3 g = surface_gradient(f, pu, pv, du, dv, a, b);
  const D3 w = -1.0 * (a * f.n_u + b * f.n_v);  // W g, W the shape operator (n_u = −W p_u)
  const double inv = 1.0 / (f.degenerate ? 1.0 : f.J * f.J);
  // W² g: w's coefficients in (p_u, p_v), as g's are found from (d_u, d_v).
  const double wu = dot(w, pu), wv = dot(w, pv);
  const double alpha = (f.G * wu - f.F * wv) * inv, beta = (f.E * wv - f.F * wu) * inv;
  const D3 w2 = -1.0 * (alpha * f.n_u + beta * f.n_v);
  const double trW = (f.E * f.N - 2 * f.F * f.M + f.G * f.L) * inv;  // k1 + k2 = 2H
  const double K = (f.L * f.N - f.M * f.M) * inv;                    // k1 k2
  const double detA = (1 - d * trW) + d * d * K;                     // (1 − d k1)(1 − d k2)
  const D3 delta = (d / detA) * ((1 - d * trW) * w + d * w2);
  const D3 c = cross(g, delta);
  const double num = std::sqrt(dot(delta, delta) + dot(c, c));
  const double den = (1 + dot(g, g)) + dot(g, delta);
  const double t = num / den;
  // θ ≤ atan(t) ≤ t: using t itself keeps the loop free of libm calls (it vectorizes) and
  // costs tightness only where t is large (tan θ / θ = 1.0033 at θ = 0.1).
  const double bound = t * (1 + kBoundRelative) + kBoundRoundoff;
  // det A ≤ 0: the offset surface folds (the exact normal turns over); den ≤ 0: the angle is
  // beyond 90°. Both, and anything non-finite, give π.
  return ((detA > 0) & (den > 0) & (bound < kPi)) ? bound : kPi;
}

}  // namespace wrinkle::kernel
