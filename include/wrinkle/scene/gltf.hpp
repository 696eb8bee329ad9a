// wrinkle/scene/gltf.hpp — glTF 2.0 import (.gltf with external or embedded buffers, .glb),
// read with tinygltf, and export of one mesh with its normal map (write_gltf, at the end).
//
// Geometry: every triangle primitive (modes TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN; indexed
// or not) of every node of the file's scene (its default scene, else scene 0, else every root
// node), in world space: positions by the node's global transform, normals by its inverse
// transpose, tangents by its upper 3 × 3, all renormalized; a negative determinant reverses
// the winding, as the spec says. Attributes POSITION (required), NORMAL, TEXCOORD_0 and
// TANGENT; texture coordinates are turned into wrinkle's convention, origin at the image's
// bottom left: (u, 1 − v). Materials (metallic-roughness, base color and normal textures with
// KHR_texture_transform), perspective cameras and KHR_lights_punctual lights are read too;
// scene/scene.hpp turns them into render objects, a camera and lights. Every accessor is checked against its buffer view and buffer
// before it is read (sparse accessors are refused); a file or a whole import larger than the
// memory budget (core/limits.hpp) is refused before it is allocated.
// Errors are GltfErrors naming the file and the JSON path, e.g.
//   "model.glb: meshes[2].primitives[0].attributes.NORMAL: accessor 7 is VEC2, not VEC3".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "wrinkle/core/error.hpp"
#include "wrinkle/raster/camera.hpp"
#include "wrinkle/surface/mesh_io.hpp"
#include "wrinkle/texture/image.hpp"
#include "wrinkle/texture/sampler.hpp"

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
  int material = -1;                      ///< index into the asset's materials, −1 for none
  std::string where;                      ///< "nodes[3] meshes[2].primitives[0]"
};

/// A material's reference to a texture: the image, the sampler's wraps and filter, and
/// KHR_texture_transform turned into wrinkle's texture coordinates (origin bottom left).
struct GltfTexture {
  int image = -1;  ///< index into GltfAsset::images
  SamplerOptions sampler{Wrap::repeat, Wrap::repeat, Filter::trilinear};
  TextureTransform transform;
};

/// A metallic-roughness material, as the file gives it (scene/scene.hpp maps it to the
/// renderer's lobes). Features the renderer does not draw are named in `unsupported`.
struct GltfMaterial {
  std::string name, where;  ///< where: "materials[1]"
  Vec4 base_color = Vec4(1, 1, 1, 1);
  std::optional<GltfTexture> base_color_texture;  ///< sRGB
  double metallic = 1, roughness = 1;
  std::optional<GltfTexture> normal_texture;
  double normal_scale = 1;
  bool blend = false;  ///< alphaMode BLEND (MASK is drawn opaque and named unsupported)
  std::vector<std::string> unsupported;  ///< e.g. "occlusionTexture", "emissiveFactor"
};

/// A perspective camera placed by its node (orthographic cameras are refused).
struct GltfCamera {
  Mat4 camera_to_world = Mat4::Identity();          ///< looks down its −Z with +Y up, as GL
  double yfov_degrees = 40, znear = 0.1, zfar = 0;  ///< zfar 0: infinite
  double aspect = 0;                                ///< width / height; 0: not given
  std::string where;
};

/// A KHR_lights_punctual light placed by its node, in world space.
struct GltfLight {
  enum class Type { directional, point, spot } type = Type::point;
  Vec3 color = Vec3(1, 1, 1);
  double intensity = 1;  ///< lux (directional) or candela (point, spot)
  Vec3 position = Vec3::Zero();
  Vec3 direction = -Vec3::UnitZ();  ///< where it shines (directional, spot)
  std::string where;
};

struct GltfAsset {
  std::vector<GltfPrimitive> primitives;
  std::vector<GltfMaterial> materials;
  std::vector<Image> images;        ///< decoded when GltfReadOptions::images; else empty
  std::vector<GltfCamera> cameras;  ///< the scene's camera nodes, in node order
  std::vector<GltfLight> lights;
};

struct GltfReadOptions {
  /// Decode the images the materials use (PNG by wrinkle's reader, JPEG by tinygltf's
  /// stb_image), each checked against the memory budget. A material's texture whose image
  /// cannot be read is a GltfError naming it: never a silent default.
  bool images = false;
};

/// Reads a .gltf or .glb file (by extension).
GltfAsset read_gltf(const std::string& path, const GltfReadOptions& options = {});

/// A primitive's mesh (moved out), with the file's tangents, if any, as its corner tangents.
TriangleMesh primitive_mesh(GltfPrimitive&& primitive);

/// All primitives of an asset as one triangle mesh (their vertices appended in order). Normals,
/// UVs and tangents (as TriangleMesh::corner_tangents) are kept only if every primitive has
/// them.
TriangleMesh merge_primitives(const GltfAsset& asset);
/// As above; a single primitive's mesh is moved, not copied.
TriangleMesh merge_primitives(GltfAsset&& asset);

/// What write_gltf writes: one mesh in one node of one scene, with one material.
struct GltfExport {
  /// Positions, normals, UVs (wrinkle's bottom-left origin, written as glTF's (s, 1 − t)) and
  /// triangles; with corner tangents, TANGENT (per vertex: split_by_tangents splits the
  /// vertices whose corners disagree). Written as floats, as glTF stores them.
  TriangleMesh mesh;
  /// A tangent-space normal map (3 channels in [0, 1]), the material's normalTexture: an
  /// embedded PNG of `normal_map_bits` (8 or 16) per sample. Empty: none.
  Image normal_map;
  int normal_map_bits = 8;
  /// The material: metallic-roughness, dielectric by default.
  Vec4 base_color = Vec4(0.8, 0.8, 0.8, 1);
  double metallic = 0, roughness = 0.5;
  std::string name = "wrinkle";  ///< the mesh's, node's and material's name
};

/// Writes a .gltf (buffers and image embedded as data URIs) or .glb (binary), by extension,
/// through a temporary file and a rename (a failure leaves no partial file). Checked against
/// the memory budget first. Throws GltfError naming the file: a mesh without triangles, indices
/// out of range, normals or UVs neither absent nor one per vertex, non-finite values, or a
/// normal map that is not 3 or 4 channels.
void write_gltf(const std::string& path, const GltfExport& asset);

}  // namespace scene
}  // namespace wrinkle
