// wrinkle/core/types.hpp — the value types used at every layer.
//
// Points, vectors and normals are Eigen fixed-size vectors, passed by const& and
// returned by value. Lengths are in model units; angles in radians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace wrinkle {
inline namespace core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 6.28318530717958647692;

/// A rectangular parameter domain [u0,u1] × [v0,v1].
struct Domain {
  double u0 = 0.0, u1 = 1.0, v0 = 0.0, v1 = 1.0;
  double u_extent() const { return u1 - u0; }
  double v_extent() const { return v1 - v0; }
};

}  // namespace core
}  // namespace wrinkle
