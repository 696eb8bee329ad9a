// wrinkle/core/math.hpp — robust scalar and vector helpers (after pbrt-v4).
//
// angle_between uses atan2(|a×b|, a·b): acos(a·b) loses every digit below ~1e-8 rad,
// while the atan2 form is accurate to rounding at every angle in [0, π].
#pragma once

#include <cmath>

#include "wrinkle/core/types.hpp"

namespace wrinkle {
inline namespace core {

/// a·b − c·d with one rounding of error (Kahan's algorithm, FMA).
inline double difference_of_products(double a, double b, double c, double d) {
  const double cd = c * d;
  const double err = std::fma(-c, d, cd);
  const double dop = std::fma(a, b, -cd);
  return dop + err;
}

/// sqrt that maps tiny negative rounding residue to 0 instead of NaN.
inline double safe_sqrt(double x) { return std::sqrt(x > 0.0 ? x : 0.0); }

/// Angle in radians between two vectors (need not be unit), in [0, π].
inline double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// Radians to degrees.
inline constexpr double degrees(double radians) { return radians * (180.0 / kPi); }

}  // namespace core
}  // namespace wrinkle
