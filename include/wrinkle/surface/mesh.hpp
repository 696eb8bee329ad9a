// wrinkle/surface/mesh.hpp — triangle meshes as surfaces: one face per triangle.
//
// Face i is triangle i = (a, b, c) over the triangle u, v ≥ 0, u + v ≤ 1, with (u, v) the
// barycentric weights of corners b and c:
//   p = (1 − u − v) p_a + u p_b + v p_c,   p_u = p_b − p_a,   p_v = p_c − p_a,   p_uu = … = 0.
// With vertex normals the face is shaded (Surface::shaded): the normal is the interpolated
// vertex normal, normalized, with its exact derivatives,
//   N = (1 − u − v) n_a + u n_b + v n_c,   n = N / |N|,
//   n_u = (I − n nᵀ)(n_b − n_a) / |N|,     n_v = (I − n nᵀ)(n_c − n_a) / |N|,
// so that the displaced surface p + d n has an exact normal like every other surface (with
// d = 0 that is the facet's normal: the shading normal is what an engine lights with).
// Without vertex normals the face is flat: n is the facet normal (glTF's rule).
// UVs interpolate alike: st = (1 − u − v) t_a + u t_b + v t_c, st_u = t_b − t_a, st_v = t_c − t_a.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "wrinkle/surface/mesh_io.hpp"
#include "wrinkle/surface/surface.hpp"

namespace wrinkle {
inline namespace surface {

/// The faces of a triangle mesh, one Surface per triangle, sharing the mesh. Throws MeshError
/// ("<name>: …") for a mesh with no triangles, non-finite values, indices out of range,
/// normals or UVs that are neither absent nor one per vertex, a zero normal, or a triangle
/// whose three normals do not all lie within 90° of their sum (its interpolated normal could
/// vanish inside it).
std::vector<SurfacePtr> mesh_faces(std::shared_ptr<const TriangleMesh> mesh,
                                   const std::string& name);

}  // namespace surface
}  // namespace wrinkle
