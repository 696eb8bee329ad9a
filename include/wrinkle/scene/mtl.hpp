// wrinkle/scene/mtl.hpp — Wavefront MTL material libraries, for OBJ meshes with usemtl groups.
//
// Read: newmtl, Kd, Ks, Ns, d (opacity), map_Kd (albedo texture, sRGB), bump / map_Bump (a
// height map; -bm s scales it, in model units per unit of the image's first channel) and norm
// (a tangent-space normal map, OpenGL convention). Texture options -o u [v [w]] and
// -s u [v [w]] (offset and scale of the texture coordinates) and -clamp on|off are honored;
// -bm only on bump maps. Other statements (Ka, Ke, illum, Ni, Tf, map_Ks, …) are kept as
// `unsupported`, for a note. Errors are MtlErrors naming the file and line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "wrinkle/core/error.hpp"
#include "wrinkle/raster/camera.hpp"
#include "wrinkle/texture/sampler.hpp"

namespace wrinkle {
inline namespace scene {

class MtlError : public Error {
 public:
  using Error::Error;
};

/// A texture statement: the file (relative to the MTL's folder, as written) and its options.
struct MtlTexture {
  std::string file;
  TextureTransform transform;  ///< from -o and -s, in wrinkle's (s, t) (OBJ's vt as given)
  bool clamp = false;          ///< -clamp on
  double bump_multiplier = 1;  ///< -bm (bump maps)
};

struct MtlMaterial {
  std::string name;
  long line = 0;  ///< of its newmtl
  Vec3 Kd = Vec3(0.8, 0.8, 0.8), Ks = Vec3::Zero();
  double Ns = 32, d = 1;
  std::optional<MtlTexture> map_Kd, bump, norm;
  std::vector<std::string> unsupported;  ///< statements read but not drawn ("map_Ks", "Ke")
};

/// Reads an MTL file. Every material keeps its name and line for messages.
std::vector<MtlMaterial> read_mtl(const std::string& path);

}  // namespace scene
}  // namespace wrinkle
