// surface/detail: the per-point arithmetic of the frame (n, J, E F G, L M N, n_u, n_v) on plain
// doubles, shared by compute_frame and the vectorized chunk loops of bump/normals.cpp.
//
// Every path calls these inline functions, so they round identically (with -ffp-contract=off
// the SIMD clones perform the same operations in the same order). They are branch-free so that
// GCC vectorizes the chunk loops across points; degenerate points are flagged, not handled
// here. Formulas: docs/MATH.md §1 and include/wrinkle/surface/frame.hpp.
#pragma once

#include <cmath>

#include "wrinkle/core/types.hpp"
#include "wrinkle/surface/frame.hpp"

namespace wrinkle::kernel {

// A bare 3-vector for the kernels only: trivially scalarized by the vectorizer, and its
// rounding order is written out here (the API uses Eigen::Vector3d).
struct D3 {
  double x, y, z;
};
inline D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline D3 operator*(double s, D3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(D3 a, D3 b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
inline D3 cross(D3 a, D3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// One division per vector, not three: a vector divide costs as much as eight multiplies here,
// and the kernels of an exact normal divided ten times a point (issue 20). The scaled
// components round twice (|error| ≤ 1 ulp instead of ½), far below the sqrt's own rounding of
// the length in the normal's direction.
inline D3 normalize(D3 a) {
  const double inv = 1.0 / std::sqrt(dot(a, a));
  return {a.x * inv, a.y * inv, a.z * inv};
}
inline D3 d3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 vec(D3 a) { return {a.x, a.y, a.z}; }

/// The first-order part of the frame: what the displaced normals need.
struct Frame {
  D3 n, n_u, n_v;
  double J, E, F, G, L, M, N;
  bool degenerate;
};

/// The first fundamental form, J and the geometric normal; n_u, n_v, L, M, N are left unset.
[[gnu::always_inline]] inline Frame first_fundamental(D3 pu, D3 pv) {
  Frame f;
  f.E = dot(pu, pu);
  f.F = dot(pu, pv);
  f.G = dot(pv, pv);
  const D3 N = cross(pu, pv);
  f.J = std::sqrt(dot(N, N));
  f.degenerate = !(f.J > kDegenerateJ * (f.E + f.G));
  const double J = f.degenerate ? 1.0 : f.J;  // keep degenerate lanes finite
  const double inv = 1.0 / J;
  f.n = {N.x * inv, N.y * inv, N.z * inv};
  return f;
}

/// The whole frame: the first fundamental form, then the second and the Weingarten n_u, n_v.
/// Always inlined, so that each SIMD clone of a chunk loop compiles it for its own ISA.
[[gnu::always_inline]] inline Frame frame(D3 pu, D3 pv, D3 puu, D3 puv, D3 pvv) {
  Frame f = first_fundamental(pu, pv);
  const double J = f.degenerate ? 1.0 : f.J;
  f.L = dot(puu, f.n);
  f.M = dot(puv, f.n);
  f.N = dot(pvv, f.n);
  const double inv = 1.0 / (J * J);  // 1 / (EG − F²) = 1 / |p_u × p_v|², free of cancellation
  f.n_u = ((f.M * f.F - f.L * f.G) * inv) * pu + ((f.L * f.F - f.M * f.E) * inv) * pv;
  f.n_v = ((f.N * f.F - f.M * f.G) * inv) * pu + ((f.M * f.F - f.N * f.E) * inv) * pv;
  return f;
}

/// A shading normal field in place of the geometric one (Surface::shaded): n, n_u, n_v
/// given, and the second fundamental form they imply (include/wrinkle/surface/frame.hpp).
[[gnu::always_inline]] inline void shade(Frame& f, D3 pu, D3 pv, D3 n, D3 n_u, D3 n_v) {
  f.n = n, f.n_u = n_u, f.n_v = n_v;
  f.L = -dot(pu, n_u);
  f.M = -0.5 * (dot(pu, n_v) + dot(pv, n_u));
  f.N = -dot(pv, n_v);
}

}  // namespace wrinkle::kernel
