#include "wrinkle/raster/camera.hpp"

#include <cmath>
#include <stdexcept>

#include "wrinkle/core/error.hpp"

namespace wrinkle::raster {

Mat4 perspective(double fovy, double aspect, double n, double f) {
  if (!(fovy > 0 && fovy < 180) || !(aspect > 0) || !(n > 0) || !(f > n) || !std::isfinite(f) ||
      !std::isfinite(aspect))
    throw ArgumentError("perspective: need 0 < fovy < 180, aspect > 0 and 0 < near < far");
  const double c = 1 / std::tan(fovy * kPi / 360);
  Mat4 P = Mat4::Zero();
  P(0, 0) = c / aspect;
  P(1, 1) = c;
  P(2, 2) = (f + n) / (n - f);
  P(2, 3) = 2 * f * n / (n - f);
  P(3, 2) = -1;
  return P;
}

Mat4 look_at(const Vec3& eye, const Vec3& center, const Vec3& up) {
  // gluLookAt has no answer when the view direction is zero or parallel to up (its matrix is
  // then NaN or rank-deficient and every pixel lands nowhere): refuse, naming the argument.
  if (!eye.allFinite()) throw SpecError("eye", "must be finite");
  if (!center.allFinite()) throw SpecError("center", "must be finite");
  if (!up.allFinite()) throw SpecError("up", "must be finite");
  const Vec3 d = center - eye;
  if (!(d.norm() > 0) || !d.allFinite())
    throw SpecError("center", "must differ from eye (the view direction is center - eye)");
  if (!(up.norm() > 0)) throw SpecError("up", "must not be the zero vector");
  const Vec3 fwd = d.normalized();
  // sin of the angle between up and the view direction; below 1e-9 rad the side vector fwd × up
  // is lost to rounding.
  if (!(fwd.cross(up.normalized()).norm() > 1e-9))
    throw SpecError(
        "up", "is parallel to the view direction center - eye; choose an up vector across it");
  const Vec3 s = fwd.cross(up).normalized();
  const Vec3 u = s.cross(fwd);
  Mat4 M = Mat4::Identity();
  M.block<1, 3>(0, 0) = s.transpose();
  M.block<1, 3>(1, 0) = u.transpose();
  M.block<1, 3>(2, 0) = -fwd.transpose();
  M(0, 3) = -s.dot(eye);
  M(1, 3) = -u.dot(eye);
  M(2, 3) = fwd.dot(eye);
  return M;
}

Mat4 translate(const Vec3& t) {
  Mat4 M = Mat4::Identity();
  M.block<3, 1>(0, 3) = t;
  return M;
}

Mat4 rotate(int axis, double degrees) {
  Mat4 M = Mat4::Identity();
  M.block<3, 3>(0, 0) = Eigen::AngleAxisd(degrees * kPi / 180, Vec3::Unit(axis)).toRotationMatrix();
  return M;
}

}  // namespace wrinkle::raster
