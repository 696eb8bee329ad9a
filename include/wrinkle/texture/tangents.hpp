// wrinkle/texture/tangents.hpp — per-corner tangent frames of triangle meshes (MikkTSpace).
//
// After Mikkelsen (2008, "Simulation of wrinkled surfaces revisited"), the scheme glTF and
// the common bakers share, so that maps baked elsewhere decode here:
//   1. per triangle, its orientation σ = sign(Δu1 Δv2 − Δu2 Δv1) and the UV-gradient tangent
//      T_f = σ (dp1·Δv2 − dp2·Δv1) ∥ ∂p/∂u;
//   2. per corner, T_f projected into the vertex normal's tangent plane and
//      normalized, weighted by the corner's angle;
//   3. vertices equal in position, normal and UV are one vertex (welded by value, as the
//      reference does), and the corners of a vertex form groups grown across shared edges
//      (an edge is shared by two triangles that run it in opposite directions) through
//      triangles of one orientation; each group's weighted sum gives one tangent (Gram-Schmidt
//      against n). A mirrored UV island, and corners of a vertex that no edge connects (a
//      bow tie, 4-way mirrored islands meeting at a point), keep their own; the bitangent sign
//      w is +1 or −1 with the orientation, so that B = w (n × T).
// A triangle of zero UV area has no orientation and starts no group: the first group (in
// triangle order) that reaches it over an edge takes it in, with that group's tangent and
// sign; it contributes nothing; a corner of it that no group reaches keeps the reference's
// default frame, T = (1, 0, 0), w = −1. A group with no usable contribution gets any tangent
// orthogonal to n. Checked by hand against Blender 3.4's MikkTSpace: a torus with sheared
// UVs agrees within 0.002° with every sign equal; the bow tie, mirrored seam and zero-area
// cases of the tests exactly. Still
// different from the reference (issue 17): triangles with collapsed positions are not given a
// neighbor's frame, and quads are not split as the reference splits them.
#pragma once

#include <vector>

#include "wrinkle/surface/mesh_io.hpp"

namespace wrinkle {
inline namespace texture {

/// Per corner (3 per triangle, in triangle order): (T.x, T.y, T.z, w). The mesh needs
/// per-vertex normals and UVs, finite, and triangles naming its vertices (ArgumentError,
/// IndexError otherwise, naming the vertex or triangle).
std::vector<Eigen::Vector4d> mikktspace_tangents(const TriangleMesh& mesh);

}  // namespace texture
}  // namespace wrinkle
