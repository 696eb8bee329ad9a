// compute_frame: the formulas of include/wrinkle/surface/frame.hpp. The normal, forms and
// Weingarten derivatives come from the shared kernel (src/surface/detail/frame_kernel.hpp), so a
// frame rounds exactly as the batch paths do.
#include "wrinkle/surface/frame.hpp"

#include <cmath>

#include "detail/frame_kernel.hpp"
#include "wrinkle/core/math.hpp"

namespace wrinkle::surface {

namespace {
// Limit of n along +v, then +u, from N(t) = N + t N' + …, used when N itself vanishes.
Vec3 taylor_limit_normal(const SurfaceSample& s) {
  const Vec3 dv = s.p_uv.cross(s.p_v) + s.p_u.cross(s.p_vv);  // ∂N/∂v
  const Vec3 du = s.p_uu.cross(s.p_v) + s.p_u.cross(s.p_uv);  // ∂N/∂u
  const double scale = s.p_uu.squaredNorm() + s.p_uv.squaredNorm() + s.p_vv.squaredNorm() +
                       s.p_u.squaredNorm() + s.p_v.squaredNorm();
  if (dv.squaredNorm() > 1e-20 * scale * scale) return dv.normalized();
  if (du.squaredNorm() > 1e-20 * scale * scale) return du.normalized();
  return Vec3::UnitZ();
}

// K, H, k1 ≥ k2 and the principal directions from E F G, L M N (J > 0).
void curvatures(const SurfaceSample& s, SurfaceFrame& f, bool shaded) {
  const double det = f.J * f.J;
  f.K = difference_of_products(f.L, f.N, f.M, f.M) / det;
  f.H = (f.E * f.N - 2 * f.F * f.M + f.G * f.L) / (2 * det);
  // Principal curvatures: eigenvalues of W = I⁻¹ II, k = H ± sqrt(H² − K).
  const double disc = safe_sqrt(f.H * f.H - f.K);
  f.k1 = f.H + disc;
  f.k2 = f.H - disc;
  // Eigenvector of W for k1 in (u, v) coordinates: (W − k1 I) x = 0.
  const double w00 = (f.G * f.L - f.F * f.M) / det, w01 = (f.G * f.M - f.F * f.N) / det;
  const double w10 = (f.E * f.M - f.F * f.L) / det, w11 = (f.E * f.N - f.F * f.M) / det;
  const Vec2 a(w01, f.k1 - w00), b(f.k1 - w11, w10);
  const Vec2 x = a.squaredNorm() >= b.squaredNorm() ? a : b;
  Vec3 d1 = x.x() * s.p_u + x.y() * s.p_v;
  const double curvature_scale = std::abs(f.k1) + std::abs(f.k2);
  if (!(disc > 1e-8 * curvature_scale) || d1.squaredNorm() == 0.0) d1 = s.p_u;  // umbilic
  if (shaded) d1 -= f.n * f.n.dot(d1);  // a shading normal need not be normal to p_u, p_v
  f.dir1 = d1.squaredNorm() > 0 ? Vec3(d1.normalized()) : f.n.unitOrthogonal();
  f.dir2 = f.n.cross(f.dir1);
}
}  // namespace

SurfaceFrame compute_frame(const SurfaceSample& s) {
  using kernel::d3;
  const kernel::Frame k = kernel::frame(d3(s.p_u), d3(s.p_v), d3(s.p_uu), d3(s.p_uv), d3(s.p_vv));
  SurfaceFrame f;
  f.E = k.E, f.F = k.F, f.G = k.G, f.J = k.J;
  if (k.degenerate) {
    f.degenerate = true;
    f.n = taylor_limit_normal(s);
    Vec3 t = s.p_u.squaredNorm() > 0 ? s.p_u : s.p_v;
    t -= f.n * f.n.dot(t);
    f.dir1 = t.squaredNorm() > 0 ? t.normalized() : f.n.unitOrthogonal();
    f.dir2 = f.n.cross(f.dir1);
    return f;
  }
  f.n = kernel::vec(k.n);
  f.L = k.L, f.M = k.M, f.N = k.N;
  f.n_u = kernel::vec(k.n_u);
  f.n_v = kernel::vec(k.n_v);
  curvatures(s, f, false);
  return f;
}

SurfaceFrame compute_frame(const SurfaceSample& s, const ShadingSample& shading) {
  using kernel::d3;
  kernel::Frame k = kernel::frame(d3(s.p_u), d3(s.p_v), d3(s.p_uu), d3(s.p_uv), d3(s.p_vv));
  kernel::shade(k, d3(s.p_u), d3(s.p_v), d3(shading.n), d3(shading.n_u), d3(shading.n_v));
  SurfaceFrame f;
  f.E = k.E, f.F = k.F, f.G = k.G, f.J = k.J;
  f.n = shading.n, f.n_u = shading.n_u, f.n_v = shading.n_v;
  f.L = k.L, f.M = k.M, f.N = k.N;
  f.degenerate = k.degenerate;
  if (k.degenerate) {
    Vec3 t = s.p_u.squaredNorm() > 0 ? s.p_u : s.p_v;
    t -= f.n * f.n.dot(t);
    f.dir1 = t.squaredNorm() > 0 ? t.normalized() : f.n.unitOrthogonal();
    f.dir2 = f.n.cross(f.dir1);
    return f;
  }
  curvatures(s, f, true);
  return f;
}

}  // namespace wrinkle::surface
