// The built-in analytic surfaces: closed-form p and derivatives (formulas in the header).
// Sphere and torus also have chunk evaluators: the same formulas with array sincos. Angles are
// taken in turns (φ = 2πu is u turns, θ = πv is v/2), by simd::sincos_turns in the scalar paths
// too: the chunk and scalar paths give the same bits, and u = 0 and u = 1 the same point.
#include "wrinkle/surface/analytic.hpp"

#include <cmath>

#include "../core/detail/simd.hpp"
#include "../core/detail/validate.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/simd_math.hpp"

namespace wrinkle::surface {

using detail::num;
using detail::require_finite;
using detail::require_positive;

Bernstein3::Bernstein3(double t) {
  const double s = 1 - t;
  b = {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
  db = {-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t};
  ddb = {6 * s, 18 * t - 12, 6 - 18 * t, 6 * t};
}

// --- plane --------------------------------------------------------------------------------
SurfaceSample Plane::eval(double u, double v) const {
  SurfaceSample s;
  s.p = Vec3(u, v, 0);
  s.p_u = Vec3::UnitX();
  s.p_v = Vec3::UnitY();
  return s;
}

// --- sphere -------------------------------------------------------------------------------
Sphere::Sphere(double radius) : radius_(radius) { require_positive("radius", radius); }

namespace {
// Fills one sample of the sphere from sin/cos of φ = 2πu and θ = πv.
inline SurfaceSample sphere_from(double R, double sf, double cf, double st, double ct) {
  const double a = kTwoPi * R, b = kPi * R;
  SurfaceSample s;
  s.p = R * Vec3(cf * st, sf * st, -ct);
  s.p_u = a * Vec3(-sf * st, cf * st, 0);
  s.p_v = b * Vec3(cf * ct, sf * ct, st);
  s.p_uu = (kTwoPi * a) * Vec3(-cf * st, -sf * st, 0);
  s.p_uv = (kPi * a) * Vec3(-sf * ct, cf * ct, 0);
  s.p_vv = (kPi * b) * Vec3(-cf * st, -sf * st, ct);
  return s;
}

// sin and cos of 2π a and 2π b, through the same kernels as the chunk paths.
struct TwoTurns {
  double s[2], c[2];
  TwoTurns(double a, double b) {
    const double t[2] = {a, b};
    simd::sincos_turns(t, s, c, 2);
  }
};
struct OneTurn {
  double s, c;
  explicit OneTurn(double a) { simd::sincos_turns(&a, &s, &c, 1); }
};
}  // namespace

SurfaceSample Sphere::eval(double u, double v) const {
  const TwoTurns a(u, 0.5 * v);
  return sphere_from(radius_, a.s[0], a.c[0], a.s[1], a.c[1]);
}

namespace {
WRINKLE_CLONES void sphere_chunk(double R, const double* __restrict s, const double* __restrict c,
                                 int n, SampleChunk& __restrict out) {
  const double a = kTwoPi * R, b = kPi * R, aa = kTwoPi * a, ab = kPi * a, bb = kPi * b;
  for (int i = 0; i < n; ++i) {
    const double sf = s[i], cf = c[i], st = s[n + i], ct = c[n + i];
    out.p[0][i] = R * (cf * st), out.p[1][i] = R * (sf * st), out.p[2][i] = R * -ct;
    out.p_u[0][i] = a * (-sf * st), out.p_u[1][i] = a * (cf * st), out.p_u[2][i] = 0;
    out.p_v[0][i] = b * (cf * ct), out.p_v[1][i] = b * (sf * ct), out.p_v[2][i] = b * st;
    out.p_uu[0][i] = aa * (-cf * st), out.p_uu[1][i] = aa * (-sf * st), out.p_uu[2][i] = 0;
    out.p_uv[0][i] = ab * (-sf * ct), out.p_uv[1][i] = ab * (cf * ct), out.p_uv[2][i] = 0;
    out.p_vv[0][i] = bb * (-cf * st), out.p_vv[1][i] = bb * (-sf * st), out.p_vv[2][i] = bb * ct;
  }
}
}  // namespace

void Sphere::eval_chunk(const double* u, const double* v, int n, SampleChunk& out) const {
  alignas(64) double half_v[kChunk] = {}, s[2 * kChunk],
                     c[2 * kChunk];  // = {}: GCC 12 -Wmaybe-uninitialized
  for (int i = 0; i < n; ++i) half_v[i] = 0.5 * v[i];
  const auto m = static_cast<std::size_t>(n);
  simd::sincos_turns(u, s, c, m);
  simd::sincos_turns(half_v, s + n, c + n, m);
  sphere_chunk(radius_, s, c, n, out);
}

// --- torus --------------------------------------------------------------------------------
Torus::Torus(double major_radius, double minor_radius)
    : major_(major_radius), minor_(minor_radius) {
  require_positive("major_radius", major_radius);
  require_positive("minor_radius", minor_radius);
  if (!(minor_radius < major_radius))
    throw SpecError("minor_radius", "must be less than major_radius (" + num(major_radius) +
                                        "), got " + num(minor_radius));
}

SurfaceSample Torus::eval(double u, double v) const {
  const TwoTurns a(u, v);
  const double sf = a.s[0], cf = a.c[0], sp = a.s[1], cp = a.c[1];
  const double r = minor_, rho = major_ + r * cp, k2 = kTwoPi * kTwoPi;
  SurfaceSample s;
  s.p = Vec3(rho * cf, rho * sf, r * sp);
  s.p_u = kTwoPi * Vec3(-rho * sf, rho * cf, 0);
  s.p_v = kTwoPi * Vec3(-r * sp * cf, -r * sp * sf, r * cp);
  s.p_uu = k2 * Vec3(-rho * cf, -rho * sf, 0);
  s.p_uv = k2 * Vec3(r * sp * sf, -r * sp * cf, 0);
  s.p_vv = k2 * Vec3(-r * cp * cf, -r * cp * sf, -r * sp);
  return s;
}

namespace {
WRINKLE_CLONES void torus_chunk(double R, double r, const double* __restrict s,
                                const double* __restrict c, int n, SampleChunk& __restrict out) {
  const double k2 = kTwoPi * kTwoPi;
  for (int i = 0; i < n; ++i) {
    const double sf = s[i], cf = c[i], sp = s[n + i], cp = c[n + i];
    const double rho = R + r * cp;
    out.p[0][i] = rho * cf, out.p[1][i] = rho * sf, out.p[2][i] = r * sp;
    out.p_u[0][i] = kTwoPi * (-rho * sf), out.p_u[1][i] = kTwoPi * (rho * cf), out.p_u[2][i] = 0;
    out.p_v[0][i] = kTwoPi * (-r * sp * cf), out.p_v[1][i] = kTwoPi * (-r * sp * sf);
    out.p_v[2][i] = kTwoPi * (r * cp);
    out.p_uu[0][i] = k2 * (-rho * cf), out.p_uu[1][i] = k2 * (-rho * sf), out.p_uu[2][i] = 0;
    out.p_uv[0][i] = k2 * (r * sp * sf), out.p_uv[1][i] = k2 * (-r * sp * cf), out.p_uv[2][i] = 0;
    out.p_vv[0][i] = k2 * (-r * cp * cf), out.p_vv[1][i] = k2 * (-r * cp * sf);
    out.p_vv[2][i] = k2 * (-r * sp);
  }
}
}  // namespace

void Torus::eval_chunk(const double* u, const double* v, int n, SampleChunk& out) const {
  alignas(64) double s[2 * kChunk], c[2 * kChunk];
  const auto m = static_cast<std::size_t>(n);
  simd::sincos_turns(u, s, c, m);
  simd::sincos_turns(v, s + n, c + n, m);
  torus_chunk(major_, minor_, s, c, n, out);
}

// --- cylinder -----------------------------------------------------------------------------
Cylinder::Cylinder(double radius, double height) : radius_(radius), height_(height) {
  require_positive("radius", radius);
  require_positive("height", height);
}

SurfaceSample Cylinder::eval(double u, double v) const {
  const OneTurn a(u);
  const double sf = a.s, cf = a.c, R = radius_;
  SurfaceSample s;
  s.p = Vec3(R * cf, R * sf, height_ * v);
  s.p_u = (kTwoPi * R) * Vec3(-sf, cf, 0);
  s.p_v = Vec3(0, 0, height_);
  s.p_uu = (-kTwoPi * kTwoPi * R) * Vec3(cf, sf, 0);
  return s;
}

// --- cone ---------------------------------------------------------------------------------
Cone::Cone(double radius, double height) : radius_(radius), height_(height) {
  require_positive("radius", radius);
  require_positive("height", height);
}

SurfaceSample Cone::eval(double u, double v) const {
  const OneTurn a(u);
  const double sf = a.s, cf = a.c, R = radius_, w = (1 - v) * R;
  SurfaceSample s;
  s.p = Vec3(w * cf, w * sf, height_ * v);
  s.p_u = (kTwoPi * w) * Vec3(-sf, cf, 0);
  s.p_v = Vec3(-R * cf, -R * sf, height_);
  s.p_uu = (-kTwoPi * kTwoPi * w) * Vec3(cf, sf, 0);
  s.p_uv = (-kTwoPi * R) * Vec3(-sf, cf, 0);
  return s;
}

// --- paraboloid ---------------------------------------------------------------------------
Paraboloid::Paraboloid(double curvature) : c_(curvature) { require_finite("curvature", curvature); }

SurfaceSample Paraboloid::eval(double u, double v) const {
  const double x = 2 * u - 1, y = 2 * v - 1;
  SurfaceSample s;
  s.p = Vec3(x, y, c_ * (x * x + y * y));
  s.p_u = Vec3(2, 0, 4 * c_ * x);
  s.p_v = Vec3(0, 2, 4 * c_ * y);
  s.p_uu = Vec3(0, 0, 8 * c_);
  s.p_vv = Vec3(0, 0, 8 * c_);
  return s;
}

// --- bicubic Bézier patch -----------------------------------------------------------------
BezierPatch::BezierPatch(const std::array<Vec3, 16>& control_points) : cp_(control_points) {
  for (std::size_t k = 0; k < 16; ++k)
    if (!detail::in_range(cp_[k]))
      throw SpecError("control_points[" + std::to_string(k) + "]",
                      "must have finite coordinates of magnitude at most 1e30");
}

SurfaceSample BezierPatch::eval(double u, double v) const {
  const Bernstein3 bu(u), bv(v);
  SurfaceSample s;
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      const Vec3& P = cp_[static_cast<std::size_t>(4 * j + i)];
      s.p += (bu.b[i] * bv.b[j]) * P;
      s.p_u += (bu.db[i] * bv.b[j]) * P;
      s.p_v += (bu.b[i] * bv.db[j]) * P;
      s.p_uu += (bu.ddb[i] * bv.b[j]) * P;
      s.p_uv += (bu.db[i] * bv.db[j]) * P;
      s.p_vv += (bu.b[i] * bv.ddb[j]) * P;
    }
  }
  return s;
}

// --- surface of revolution ----------------------------------------------------------------
Revolution::Revolution(const std::array<Vec2, 4>& profile) : profile_(profile) {
  for (std::size_t k = 0; k < 4; ++k) {
    const std::string f = "profile[" + std::to_string(k) + "]";
    if (!detail::in_range(profile_[k]))
      throw SpecError(f, "must have finite coordinates of magnitude at most 1e30");
    if (profile_[k].x() < 0)
      throw SpecError(f, "radius r must be non-negative, got " + num(profile_[k].x()));
  }
}

SurfaceSample Revolution::eval(double u, double v) const {
  const Bernstein3 bv(v);
  Vec2 q = Vec2::Zero(), dq = Vec2::Zero(), ddq = Vec2::Zero();
  for (std::size_t j = 0; j < 4; ++j) {
    q += bv.b[j] * profile_[j];
    dq += bv.db[j] * profile_[j];
    ddq += bv.ddb[j] * profile_[j];
  }
  const OneTurn a(u);
  const double sf = a.s, cf = a.c;
  const double r = q.x(), dr = dq.x(), ddr = ddq.x();
  SurfaceSample s;
  s.p = Vec3(r * cf, r * sf, q.y());
  s.p_u = (kTwoPi * r) * Vec3(-sf, cf, 0);
  s.p_v = Vec3(dr * cf, dr * sf, dq.y());
  s.p_uu = (-kTwoPi * kTwoPi * r) * Vec3(cf, sf, 0);
  s.p_uv = (kTwoPi * dr) * Vec3(-sf, cf, 0);
  s.p_vv = Vec3(ddr * cf, ddr * sf, ddq.y());
  return s;
}

}  // namespace wrinkle::surface
