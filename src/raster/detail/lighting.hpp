// Internal: the renderer's per-pixel lighting on structure-of-arrays batches, so that the
// loops vectorize (src/raster/lighting.cpp, compiled for AVX-512, AVX2 and baseline x86-64).
// Formulas: include/wrinkle/raster/renderer.hpp.
#pragma once

#include <cstddef>
#include <vector>

#include "wrinkle/core/types.hpp"

namespace wrinkle::lighting {

/// n pixels in SoA: eye-space point P, unit normal N, unit view vector V, albedo K, color C.
struct Batch {
  std::vector<double> px, py, pz, nx, ny, nz, vx, vy, vz, kr, kg, kb, cr, cg, cb, t0, t1;
  std::size_t n = 0;
  void resize(std::size_t count);
};

/// P = A p + t, N = normalize(M n), V = normalize(−P); with two_sided, N is flipped where it faces away.
/// `affine` is the 3 × 4 row-major [A | t], `normal_matrix` the 3 × 3 row-major M.
void transform(const double (&affine)[12], const double (&normal_matrix)[9], const Vec3* points,
               const Vec3* normals, bool two_sided, Batch& b);

/// C = ambient · K.
void ambient(double ambient, Batch& b);

enum class Model { lambert, phong, blinn_phong };

/// C += c (max(N·L, 0) K + [N·L > 0] max(x, 0)^s Ks), x = R·V (phong) or N·H (blinn-phong);
/// `position` is the eye-space light position, or for a directional light the unit
/// direction towards it. `weight` (or null: 1) scales each pixel's contribution.
void add_light(const Vec3& position, bool directional, const Vec3& color, Model model, double ks,
               double shininess, Batch& b, const double* weight = nullptr);

}  // namespace wrinkle::lighting
