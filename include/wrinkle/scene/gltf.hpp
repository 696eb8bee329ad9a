// wrinkle/scene/gltf.hpp — glTF 2.0 import (.gltf with external or embedded buffers, .glb),
// read with tinygltf.
//
// Geometry: every triangle primitive (modes TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN; indexed
// or not) of every node of the file's scene (its default scene, else scene 0, else every root
// node), in world space: positions by the node's global transform, normals by its inverse
// transpose, tangents by its upper 3 × 3, all renormalized; a negative determinant reverses
// the winding, as the spec says. Attributes POSITION (required), NORMAL, TEXCOORD_0 and
// TANGENT; texture coordinates are turned into wrinkle's convention, origin at the image's
// bottom left: (u, 1 − v). Every accessor is checked against its buffer view and buffer
// before it is read (sparse accessors are refused); a file or a whole import larger than the
// memory budget (core/limits.hpp) is refused before it is allocated.
// Errors are GltfErrors naming the file and the JSON path, e.g.
//   "model.glb: meshes[2].primitives[0].attributes.NORMAL: accessor 7 is VEC2, not VEC3".
#pragma once

#include <string>
#include <vector>

#include "wrinkle/core/error.hpp"
#include "wrinkle/surface/mesh_io.hpp"

namespace wrinkle {
inline namespace scene {

/// A malformed or unreadable glTF file; the message starts with the file name.
class GltfError : public Error {
 public:
  using Error::Error;
};

/// One triangle primitive of one node, in world space.
struct GltfPrimitive {
  TriangleMesh mesh;                      ///< normals and uvs empty when the file has none
  std::vector<Eigen::Vector4d> tangents;  ///< per vertex (xyz, w), empty when none given
  int material = -1;                      ///< index into the file's materials, −1 for none
  std::string where;                      ///< "nodes[3] meshes[2].primitives[0]"
};

struct GltfAsset {
  std::vector<GltfPrimitive> primitives;
};

/// Reads a .gltf or .glb file (by extension). Images are not decoded here.
GltfAsset read_gltf(const std::string& path);

/// All primitives of an asset as one triangle mesh (their vertices appended in order). Normals,
/// UVs and tangents (as TriangleMesh::corner_tangents) are kept only if every primitive has
/// them.
TriangleMesh merge_primitives(const GltfAsset& asset);
/// As above; a single primitive's mesh is moved, not copied.
TriangleMesh merge_primitives(GltfAsset&& asset);

}  // namespace scene
}  // namespace wrinkle
