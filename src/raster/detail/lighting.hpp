// Internal: the renderer's per-pixel lighting on structure-of-arrays batches, so that the
// loops vectorize (src/raster/lighting.cpp, compiled for AVX-512, AVX2 and baseline x86-64).
// Formulas: include/wrinkle/raster/renderer.hpp.
#pragma once

#include <cstddef>
#include <vector>

#include "wrinkle/bump/normals.hpp"
#include "wrinkle/core/types.hpp"

namespace wrinkle::lighting {

/// n pixels in SoA: eye-space point P, unit normal N, unit view vector V, albedo K, color C.
struct Batch {
  std::vector<double> px, py, pz, nx, ny, nz, vx, vy, vz, kr, kg, kb, cr, cg, cb, t0, t1;
  /// With `varying` (specular anti-aliasing): a lobe exponent s and a lobe scale per pixel,
  /// which replace add_light's shininess (Ks stays). With `anisotropic` (blinn-phong), the
  /// exponent depends on the direction d of H's tangential part h = H − (n·H) n instead:
  /// s = dᵀ Q d − 2, Q symmetric (xx xy xz yy yz zz).
  std::vector<double> shine, lobe;
  std::vector<double> q[6];
  bool varying = false, anisotropic = false;
  std::size_t n = 0;
  void resize(std::size_t count);
};

/// P = A p + t, N = normalize(M n), V = normalize(−P); with two_sided, N is flipped where it faces away.
/// `affine` is the 3 × 4 row-major [A | t], `normal_matrix` the 3 × 3 row-major M.
void transform(const double (&affine)[12], const double (&normal_matrix)[9], const Vec3* points,
               const Vec3* normals, bool two_sided, Batch& b);

/// Specular anti-aliasing (Material::specular_aa): from each pixel's normal spread (model space;
/// `means[k]` the mean normal n̄, whose eye-space image is the batch's N, and `spread` its
/// covariances and lengths as arrays, bump::NormalSpreadArrays), the lobe of
/// the pixel: its covariance to eye space through the normal's Jacobian (I − N Nᵀ) M / |M n̄|
/// (M = normal_matrix, row-major), σ² = ½ tr per axis, then
///   toksvig     s' = f s, f = L/(L + s(1 − L)), lobe (1 + f s)/(1 + s); L = spread.length or 1 − σ²;
///   footprint   (blinn-phong, `anisotropic`) Q = A⁻¹ on the tangent plane, A = I/(s + 2) + C,
///               lobe (1/(s + 2))/√det A; (phong) s' = 2/(2/(s + 2) + 8σ²) − 2, lobe (s' + 2)/(s + 2);
/// and diffuse[k], what the diffuse term sees of the normal (L, or 1 − σ²). Sets b.varying.
/// `variance` scales the footprint's covariance (Material::specular_aa_variance).
void spread_lobes(const double (&normal_matrix)[9], const Vec3* means,
                  const NormalSpreadArrays& spread, double shininess, bool toksvig,
                  bool anisotropic, double variance, Batch& b, double* diffuse);

/// C = ambient · K.
void ambient(double ambient, Batch& b);

enum class Model { lambert, phong, blinn_phong };

/// C += c (max(N·L, 0) K + [N·L > 0] max(x, 0)^s Ks), x = R·V (phong) or N·H (blinn-phong);
/// `position` is the eye-space light position, or for a directional light the unit
/// direction towards it. `weight` (or null: 1) scales each pixel's contribution.
void add_light(const Vec3& position, bool directional, const Vec3& color, Model model, double ks,
               double shininess, Batch& b, const double* weight = nullptr);

}  // namespace wrinkle::lighting
