// The body of the glTF targets: whatever read_gltf accepts must make mesh surfaces with unit
// normals, or be refused by mesh_faces with a wrinkle::Error; small meshes with normals and
// UVs also get MikkTSpace tangents, which must be finite.
#pragma once

#include "fuzz_file_common.hpp"

namespace wrinkle::fuzz {

inline int fuzz_gltf(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const std::string path = as_file(data, size, suffix);
  guard([&] {
    const GltfAsset a = read_gltf(path);
    auto mesh = std::make_shared<const TriangleMesh>(merge_primitives(a));
    if (mesh->triangles.size() > 4096) return;  // keep each execution short
    SurfaceSet s;
    s.faces = mesh_faces(mesh, path);
    exercise(s);
    if (!mesh->normals.empty() && !mesh->uvs.empty())
      for (const Eigen::Vector4d& t : mikktspace_tangents(*mesh))
        require(t.allFinite(), "MikkTSpace tangent finite");
  });
  return 0;
}

}  // namespace wrinkle::fuzz
