// wrinkle/texture/tangents.hpp — per-corner tangent frames of triangle meshes (MikkTSpace).
//
// After Mikkelsen (2008, "Simulation of wrinkled surfaces revisited"), the scheme glTF and
// the common bakers share, so that maps baked elsewhere decode here:
//   1. per triangle, its orientation σ = sign(Δu1 Δv2 − Δu2 Δv1) and the UV-gradient tangent
//      T_f = σ (dp1·Δv2 − dp2·Δv1) ∥ ∂p/∂u and bitangent B_f = σ (dp2·Δu1 − dp1·Δu2) ∥ ∂p/∂v;
//   2. per corner, T_f and B_f projected into the vertex normal's tangent plane and
//      normalized, weighted by the corner's angle;
//   3. corners of one vertex with the same orientation are welded: their weighted sums give
//      one tangent (Gram-Schmidt against n); a mirrored UV island (the other orientation) keeps
//      its own tangent, and the bitangent sign w is +1 or −1 with the orientation, so that
//      B = w (n × T).
// Degenerate UV triangles contribute nothing; a vertex with no usable contribution gets any
// tangent orthogonal to n. Differences from the reference implementation: vertices are welded
// by index (the mesh's own sharing), not by comparing position, normal and UV values.
#pragma once

#include <vector>

#include "wrinkle/surface/mesh_io.hpp"

namespace wrinkle {
inline namespace texture {

/// Per corner (3 per triangle, in triangle order): (T.x, T.y, T.z, w). The mesh needs
/// per-vertex normals and UVs (ArgumentError otherwise).
std::vector<Eigen::Vector4d> mikktspace_tangents(const TriangleMesh& mesh);

}  // namespace texture
}  // namespace wrinkle
