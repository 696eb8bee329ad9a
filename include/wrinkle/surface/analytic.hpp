// wrinkle/surface/analytic.hpp — the eight built-in analytic surfaces (docs/MATH.md §1).
//
// Each has closed-form first and second derivatives, checked in tests against central
// differences and against the autodiff FormulaSurface of the same formula. φ = 2πu.
//   plane       (u, v, 0)                                            n = +z
//   sphere      R (cos φ sin θ, sin φ sin θ, −cos θ), θ = πv          outward; poles at v = 0, 1
//   torus       ((R + r cos ψ) cos φ, (R + r cos ψ) sin φ, r sin ψ), ψ = 2πv   outward
//   cylinder    (R cos φ, R sin φ, H v)                              outward
//   cone        ((1 − v) R cos φ, (1 − v) R sin φ, H v)              outward; apex at v = 1
//   paraboloid  (x, y, c (x² + y²)), x = 2u − 1, y = 2v − 1           n·z > 0
//   bezier      Σ B_i(u) B_j(v) P_ij, P_ij = control[4 j + i]        oriented by the control net
//   revolution  (r(v) cos φ, r(v) sin φ, z(v)), (r, z) a cubic Bézier  outward where z' > 0
// Constructors validate their parameters and throw SpecError naming the parameter.
#pragma once

#include <array>

#include "wrinkle/surface/surface.hpp"

namespace wrinkle {
inline namespace surface {

class Plane final : public Surface {
 public:
  SurfaceSample eval(double u, double v) const override;
  std::string type() const override { return "plane"; }
};

class Sphere final : public Surface {
 public:
  explicit Sphere(double radius);
  SurfaceSample eval(double u, double v) const override;
  void eval_chunk(const double* u, const double* v, int n, SampleChunk& out) const override;
  std::string type() const override { return "sphere"; }
  double radius() const { return radius_; }

 private:
  double radius_;
};

class Torus final : public Surface {
 public:
  Torus(double major_radius, double minor_radius);
  SurfaceSample eval(double u, double v) const override;
  void eval_chunk(const double* u, const double* v, int n, SampleChunk& out) const override;
  std::string type() const override { return "torus"; }
  double major_radius() const { return major_; }
  double minor_radius() const { return minor_; }

 private:
  double major_, minor_;
};

class Cylinder final : public Surface {
 public:
  Cylinder(double radius, double height);
  SurfaceSample eval(double u, double v) const override;
  std::string type() const override { return "cylinder"; }

 private:
  double radius_, height_;
};

class Cone final : public Surface {
 public:
  Cone(double radius, double height);
  SurfaceSample eval(double u, double v) const override;
  std::string type() const override { return "cone"; }

 private:
  double radius_, height_;
};

class Paraboloid final : public Surface {
 public:
  explicit Paraboloid(double curvature);
  SurfaceSample eval(double u, double v) const override;
  std::string type() const override { return "paraboloid"; }

 private:
  double c_;
};

/// Bicubic Bézier patch; control point P_ij (i along u, j along v) at index 4 j + i.
class BezierPatch final : public Surface {
 public:
  explicit BezierPatch(const std::array<Vec3, 16>& control_points);
  SurfaceSample eval(double u, double v) const override;
  std::string type() const override { return "bezier"; }

 private:
  std::array<Vec3, 16> cp_;
};

/// Surface of revolution about z of a cubic Bézier profile (r(t), z(t)), t = v.
class Revolution final : public Surface {
 public:
  explicit Revolution(const std::array<Vec2, 4>& profile);
  SurfaceSample eval(double u, double v) const override;
  std::string type() const override { return "revolution"; }

 private:
  std::array<Vec2, 4> profile_;
};

/// Cubic Bernstein basis B_0..B_3 at t and its first and second derivatives.
struct Bernstein3 {
  std::array<double, 4> b, db, ddb;
  explicit Bernstein3(double t);
};

}  // namespace surface
}  // namespace wrinkle
