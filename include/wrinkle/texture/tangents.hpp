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
//      triangles of one orientation; each group's weighted sum, normalized, is its
//      tangent. A mirrored UV island, and corners of a vertex that no edge connects (a
//      bow tie, 4-way mirrored islands meeting at a point), keep their own; the bitangent sign
//      w is +1 or −1 with the orientation, so that B = w (n × T).
// As the reference treats them:
//   - a degenerate triangle (two corners at one position) takes part in nothing: each corner
//     copies the frame of the first good corner of the same welded vertex (the default below
//     if there is none);
//   - a triangle with no tangent of its own (zero UV area, or collinear positions so that ∂p/∂u
//     or ∂p/∂v vanishes) starts no group: the first
//     group (in triangle order) that reaches it over an edge takes it in, with that group's
//     tangent and sign, and it adds nothing to the sum;
//   - the two triangles of a quad (TriangleMesh::faces, split by quad_split_02) share the
//     quad's corners, take one orientation (the larger UV area's) if they disagree, a
//     diagonal corner that two groups write gets their normalized mean, and if one of them is
//     degenerate its lone corner copies the good one's corner at the same position;
//   - a corner no group reaches keeps the default frame T = (1, 0, 0), w = −1, and a group
//     whose projected sum vanishes has T = 0 (the reference's normalize-if-not-zero);
//   - the angle weight of an edge that projects to zero is π/2.
// These decisions are taken in float, as the reference takes them. Checked by hand against
// Blender 3.4's MikkTSpace (the tests name the cases and figures).
// Not reproduced: the reference's split of a group into subgroups whose tangents point
// exactly opposite (its 180° default threshold; no such group arises from a valid mesh
// without exactly antiparallel ∂p/∂u in one orientation).
#pragma once

#include <vector>

#include "wrinkle/surface/mesh_io.hpp"

namespace wrinkle {
inline namespace texture {

/// Per corner (3 per triangle, in triangle order): (T.x, T.y, T.z, w). The mesh needs
/// per-vertex normals and UVs, finite, triangles naming its vertices, and no face numbers or
/// one per triangle (ArgumentError, IndexError otherwise, naming the vertex or triangle).
std::vector<Eigen::Vector4d> mikktspace_tangents(const TriangleMesh& mesh);

}  // namespace texture
}  // namespace wrinkle
