// wrinkle/bump/tessellate.hpp — triangle meshes of any surface, with the parameter of each vertex.
//
// Each face's domain is sampled on a uniform (N_u+1)×(N_v+1) grid of (u, v) (a triangular grid
// i + j ≤ N on Loop faces and mesh triangles); each grid quad a = (i,j), b = (i+1,j),
// c = (i,j+1), d = (i+1,j+1) becomes the triangles (a, b, d), (a, d, c), counter-clockwise in
// (u, v), so they face along p_u × p_v. Optionally the vertices are displaced to p + d n.
//
// Welding (the default): a vertex that faces share — on a common edge or corner, or on a seam
// of one face such as the torus's u = 0 and u = 1 — is evaluated once, by the lowest-numbered
// face, and every face that meets there uses that position bit for bit, so the faces meet
// exactly (two subdivision patches evaluate their common edge up to 1.3e-15 apart: welding by
// value alone would leave those cracks). Such vertices become one vertex where their normals
// and texture coordinates agree too, and stay separate vertices with the same position where
// they do not (a UV seam, a crease of the bump), as glTF requires. Points count as shared when
// they lie within 1e-9 of the mesh's bounding-box diagonal.
//
// Texture coordinates (mesh.uvs) are the surface's atlas (Atlas below).
#pragma once

#include <array>
#include <vector>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/bump/normals.hpp"
#include "wrinkle/bump/surface_set.hpp"
#include "wrinkle/surface/mesh_io.hpp"

namespace wrinkle {
inline namespace bump {

struct Tessellation {
  TriangleMesh mesh;            ///< positions, normals (unit), triangles, uvs (the atlas)
  std::vector<int> face;        ///< per vertex: the face it lies on (the one that evaluated it)
  std::vector<Vec2> parameter;  ///< per vertex: its (u, v) on that face
  /// Per triangle (tessellate only): its face, and each corner's (u, v) on that face. A welded
  /// vertex has one (face, u, v) above, but a triangle of another face reaches it at its own.
  std::vector<int> triangle_face;
  std::vector<std::array<Vec2, 3>> corner_parameter;
};

/// How a generated atlas is laid out: for a texture of `size` × `size` texels, charts on whole
/// texels with `gutter` texels around each (at least 4, so that bilinear lookups and a few mip
/// levels stay inside a chart's own texels once the gutters are dilated).
struct AtlasOptions {
  int size = 2048;
  int gutter = 4;
};

/// Where face f's (u, v) lands in texture space (s, t ∈ [0, 1], bottom-left origin):
///  - the faces' own texture coordinates, where they have them (a subdivision surface with a
///    face-varying UV set, a triangle mesh with UVs): `surface`;
///  - a one-face surface without them: its (u, v) normalized by its domain, as bake_normal_map
///    lays its texels: `domain`;
///  - otherwise one chart per face, in a grid of ⌈√F⌉ columns, each chart the largest square of
///    whole texels its cell holds inside the gutters (a triangle face the lower-left half of
///    its square): `generated`.
class Atlas {
 public:
  enum class Kind { surface, domain, generated };
  /// Throws ArgumentError for a size below 16 or above 65536, or a gutter below 0 (or so wide
  /// that no chart has a texel).
  explicit Atlas(const SurfaceSet& surface, const AtlasOptions& options = {});
  Kind kind() const { return kind_; }
  /// The texture coordinates of (u, v) on face f, and their derivatives along u and v.
  UVSample at(int face, double u, double v) const;

 private:
  std::vector<SurfacePtr> faces_;
  Kind kind_;
  Domain domain_;
  int columns_ = 1;
  double cell_ = 1, inset_ = 0, chart_ = 1;  // in texture units
};

struct TessellateOptions {
  int resolution = 16;    ///< grid cells per face along u, 1 … 4096
  int resolution_v = 0;   ///< grid cells along v; 0: the same as along u (Loop faces: ignored)
  DisplacementPtr bump;   ///< optional; normals then follow `method`
  bool displace = false;  ///< move vertices to p + d n (needs bump)
  NormalMethod method = NormalMethod::exact;
  bool weld = true;    ///< weld the vertices faces share (above); false: each face its own
  AtlasOptions atlas;  ///< the layout of a generated atlas
  int threads = 0;     ///< 0: thread_count() (set_default_threads, WRINKLE_THREADS, all cores)
};

/// The tessellation described above; throws ArgumentError for a bad resolution, and
/// Error when the mesh would need more memory than the budget (core/limits.hpp), before
/// allocating it.
Tessellation tessellate(const SurfaceSet& surface, const TessellateOptions& options);

/// How many vertices and triangles tessellate() makes before welding (an upper bound after),
/// without making them.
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
