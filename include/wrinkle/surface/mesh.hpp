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

/// Normalizes every finite, nonzero vertex normal that is not already unit (within 1e-12 in
/// its squared length): what mesh_faces does to a copy, done in place.
void normalize_vertex_normals(TriangleMesh& mesh);

/// Structure-of-arrays texture coordinates for up to kChunk points (UVSample's fields).
struct TextureChunk {
  alignas(64) double st[2][kChunk];
  alignas(64) double st_u[2][kChunk];
  alignas(64) double st_v[2][kChunk];
};

/// A triangle mesh packed for evaluation in chunks of mixed faces (a rendered tile's fragments
/// of many small triangles, in one call instead of one per triangle): each vertex's position,
/// normal and texture coordinates in one 64-byte record, one cache line, so that a triangle's
/// corners cost three lines instead of nine. The arithmetic is mesh_faces' (the results are
/// bit-identical).
class PackedMesh {
 public:
  /// The mesh's normals must be unit (normalize_vertex_normals) and its triangles valid
  /// (mesh_faces validates them); throws MeshError otherwise.
  explicit PackedMesh(std::shared_ptr<const TriangleMesh> mesh);
  const TriangleMesh& mesh() const { return *mesh_; }
  /// Triangle face[i] at (u[i], v[i]) for i < n ≤ kChunk (faces valid): the samples into S; the
  /// shading samples into H when the mesh has normals and H is non-null; the texture
  /// coordinates into T when it has UVs and T is non-null.
  void eval_chunk(const int* face, const double* u, const double* v, int n, SampleChunk& S,
                  ShadingChunk* H, TextureChunk* T) const;
  /// Triangle `face`'s interpolated per-corner frame (its Surface::tangent_space).
  std::optional<TangentSpace> tangent_space(int face, double u, double v) const;

 private:
  struct alignas(64) Vertex {
    double p[3], n[3], st[2];
  };
  std::shared_ptr<const TriangleMesh> mesh_;
  std::vector<Vertex> vertices_;
};

}  // namespace surface
}  // namespace wrinkle
