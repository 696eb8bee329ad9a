// wrinkle/bump/tessellate.hpp — triangle meshes of any surface, with the parameter of each vertex.
//
// Each face's domain is sampled on a uniform (N_u+1)×(N_v+1) grid of (u, v) (a triangular grid
// i + j ≤ N on Loop faces); each grid quad a = (i,j), b = (i+1,j), c = (i,j+1), d = (i+1,j+1)
// becomes the triangles (a, b, d), (a, d, c), counter-clockwise in (u, v), so they face
// along p_u × p_v. Faces do not share vertices (seams are duplicated): every vertex keeps
// its own (face, u, v). Optionally the vertices are displaced to p + d n.
#pragma once

#include <vector>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/bump/normals.hpp"
#include "wrinkle/bump/surface_set.hpp"
#include "wrinkle/surface/mesh_io.hpp"

namespace wrinkle {
inline namespace bump {

struct Tessellation {
  TriangleMesh mesh;            ///< positions, normals (unit), triangles; uvs = (u, v)
  std::vector<int> face;        ///< per vertex: the face it lies on
  std::vector<Vec2> parameter;  ///< per vertex: its (u, v) on that face
};

struct TessellateOptions {
  int resolution = 16;    ///< grid cells per face along u, 1 … 4096
  int resolution_v = 0;   ///< grid cells along v; 0: the same as along u (Loop faces: ignored)
  DisplacementPtr bump;   ///< optional; normals then follow `method`
  bool displace = false;  ///< move vertices to p + d n (needs bump)
  NormalMethod method = NormalMethod::exact;
};

/// The tessellation described above; throws ArgumentError for a bad resolution, and
/// Error when the mesh would need more memory than the budget (core/limits.hpp), before
/// allocating it.
Tessellation tessellate(const SurfaceSet& surface, const TessellateOptions& options);

/// How many vertices and triangles tessellate() makes, without making them.
struct TessellationSize {
  std::size_t vertices = 0, triangles = 0;
};
TessellationSize tessellation_size(const SurfaceSet& surface, const TessellateOptions& options);

/// Its topology only: triangles, face and parameter per vertex; no positions, normals or uvs
/// (for callers that evaluate the vertices themselves, e.g. in parallel).
Tessellation tessellate_grid(const SurfaceSet& surface, const TessellateOptions& options);
/// The same into an existing Tessellation, reusing its memory (its other fields are cleared).
void tessellate_grid(const SurfaceSet& surface, const TessellateOptions& options,
                     Tessellation& out);

}  // namespace bump
}  // namespace wrinkle
