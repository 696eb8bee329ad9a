// wrinkle/raster/camera.hpp — the transforms of the fixed-function pipeline (OpenGL conventions).
//
// Camera space is right-handed and looks along −z (docs/MATH.md §5). perspective() is gluPerspective:
//   f = cot(fovy/2),  P = [[f/aspect, 0, 0, 0], [0, f, 0, 0],
//                         [0, 0, (far+near)/(near−far), 2 far near/(near−far)], [0, 0, −1, 0]]
// so that z_ndc = −1 at the near plane and +1 at the far plane.
#pragma once

#include <Eigen/Geometry>

#include "wrinkle/core/types.hpp"

namespace wrinkle {
inline namespace raster {

using Mat4 = Eigen::Matrix4d;
using Vec4 = Eigen::Vector4d;

/// gluPerspective; fovy in degrees; throws ArgumentError for a bad frustum.
Mat4 perspective(double fovy_degrees, double aspect, double near, double far);
/// gluLookAt. Throws SpecError whose field() is "eye", "center" or "up" for a degenerate
/// camera: a non-finite argument, eye = center, a zero up, or up parallel to center − eye.
Mat4 look_at(const Vec3& eye, const Vec3& center, const Vec3& up);
Mat4 translate(const Vec3& t);
/// Rotation about a coordinate axis (0 = x, 1 = y, 2 = z) by degrees, right-handed.
Mat4 rotate(int axis, double degrees);

}  // namespace raster
}  // namespace wrinkle
