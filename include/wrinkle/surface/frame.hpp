// wrinkle/surface/frame.hpp — normal, fundamental forms and curvature from a sample.
//
//   N = p_u × p_v, J = |N|, n = N / J
//   E = p_u·p_u, F = p_u·p_v, G = p_v·p_v              (EG − F² = J²)
//   L = p_uu·n,  M = p_uv·n,  Nn = p_vv·n
//   Weingarten: n_u = ((M F − L G) p_u + (L F − M E) p_v) / J²
//               n_v = ((Nn F − M G) p_u + (M F − Nn E) p_v) / J²
//   K = (L Nn − M²) / J²,  H = (E Nn − 2 F M + G L) / (2 J²)
//
// EG − F² is evaluated as |p_u × p_v|², which does not cancel when p_u ∥ p_v nearly.
// Sign convention: the shape operator W maps p_u ↦ −n_u; its eigenvalues k1 ≥ k2 are the
// principal curvatures. With the outward normal a sphere of radius R has k1 = k2 = H = −1/R
// and K = 1/R² (docs/MATH.md's H formula with L = p_uu·n).
//
// Degenerate samples (J ≤ 1e-10 (E + G)): `degenerate` is set and n is the limit of the
// normal along +v (or +u if p_v × … vanishes too), from the first-order Taylor expansion
// of N; curvature fields are zero. Surface::frame(u, v) replaces these with limits taken
// from the interior of the domain.
#pragma once

#include "wrinkle/core/types.hpp"
#include "wrinkle/surface/surface.hpp"

namespace wrinkle {
inline namespace surface {

/// The local differential geometry of a surface at one point.
struct SurfaceFrame {
  Vec3 n = Vec3::UnitZ();            ///< unit normal p_u × p_v / J
  double J = 0.0;                    ///< |p_u × p_v|, area element
  double E = 0.0, F = 0.0, G = 0.0;  ///< first fundamental form
  double L = 0.0, M = 0.0, N = 0.0;  ///< second fundamental form (p_uu·n, p_uv·n, p_vv·n)
  Vec3 n_u = Vec3::Zero(), n_v = Vec3::Zero();  ///< ∂n/∂u, ∂n/∂v (Weingarten)
  double K = 0.0;                               ///< Gaussian curvature
  double H = 0.0;                               ///< mean curvature (negative for outward convex)
  double k1 = 0.0, k2 = 0.0;                    ///< principal curvatures, k1 ≥ k2
  Vec3 dir1 = Vec3::UnitX(), dir2 = Vec3::UnitY();  ///< unit principal directions
  bool degenerate = false;  ///< J ≈ 0 here: fields are limits (see Surface::frame)
};

/// Relative threshold on J / (E + G) below which a sample is degenerate.
inline constexpr double kDegenerateJ = 1e-10;

/// The frame computed from one sample (pure function, see the header comment).
SurfaceFrame compute_frame(const SurfaceSample& s);

/// The frame of a shaded surface (Surface::shaded): J and E, F, G from p_u and p_v as above,
/// but n, n_u and n_v are the shading field's, and the second fundamental form is the one that
/// field implies, L = −p_u·n_u, M = −(p_u·n_v + p_v·n_u)/2, N = −p_v·n_v (Weingarten read
/// backwards; for a true normal field these are the usual L, M, N), with the curvatures from
/// them. `degenerate` still flags J ≈ 0, where n stays the shading normal.
SurfaceFrame compute_frame(const SurfaceSample& s, const ShadingSample& shading);

}  // namespace surface
}  // namespace wrinkle
