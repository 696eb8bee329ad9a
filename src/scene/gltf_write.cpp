// glTF 2.0 export through tinygltf: one mesh, one node, one material with an optional
// normalTexture (include/wrinkle/scene/gltf.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <tiny_gltf.h>

#include "../core/detail/atomic_write.hpp"
#include "../core/detail/memory.hpp"
#include "../core/detail/path.hpp"
#include "wrinkle/core/limits.hpp"
#include "wrinkle/core/version.hpp"
#include "wrinkle/scene/gltf.hpp"

namespace wrinkle::scene {
namespace {

// Appends a buffer view of `bytes` to buffer 0 (4-byte aligned, as accessors need), filled by
// fill(pointer); returns its index. The buffer is reserved whole beforehand, so nothing moves.
template <class Fill>
int add_view(tinygltf::Model& m, std::size_t bytes, int target, Fill fill) {
  std::vector<unsigned char>& b = m.buffers[0].data;
  b.resize((b.size() + 3) / 4 * 4, 0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = b.size();
  v.byteLength = bytes;
  v.target = target;
  b.resize(b.size() + bytes);
  fill(b.data() + v.byteOffset);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

// An accessor over `count` float vectors of `dim` components; value(k, out) writes vector k.
// POSITION must have min and max (of the stored floats): `bounds`.
template <class Value>
int add_floats(tinygltf::Model& m, std::size_t count, int dim, bool bounds, Value value) {
  const auto d = static_cast<std::size_t>(dim);
  tinygltf::Accessor a;
  std::vector<double> lo(d, std::numeric_limits<double>::infinity()),
      hi(d, -std::numeric_limits<double>::infinity());
  a.bufferView =
      add_view(m, count * d * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER, [&](unsigned char* p) {
        float x[4];
        for (std::size_t k = 0; k < count; ++k) {
          value(k, x);
          std::memcpy(p + k * d * sizeof(float), x, d * sizeof(float));
          if (bounds)
            for (std::size_t c = 0; c < d; ++c)
              lo[c] = std::min(lo[c], static_cast<double>(x[c])),
              hi[c] = std::max(hi[c], static_cast<double>(x[c]));
        }
      });
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = dim == 2 ? TINYGLTF_TYPE_VEC2 : dim == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
  a.count = count;
  if (bounds) a.minValues = lo, a.maxValues = hi;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

}  // namespace

void write_gltf(const std::string& path, const GltfExport& asset) {
  const std::string ext = detail::lower_extension(path);
  if (ext != "gltf" && ext != "glb")
    throw GltfError(path + ": unknown glTF extension '." + ext + "' (expected .gltf or .glb)");
  const TriangleMesh& mesh = asset.mesh;
  const std::size_t nv = mesh.positions.size();
  if (mesh.triangles.empty()) throw GltfError(path + ": the mesh has no triangles");
  if ((!mesh.normals.empty() && mesh.normals.size() != nv) ||
      (!mesh.uvs.empty() && mesh.uvs.size() != nv))
    throw GltfError(path + ": normals and texture coordinates must be absent or one per vertex");
  for (const auto& t : mesh.triangles)
    for (const int k : t)
      if (k < 0 || static_cast<std::size_t>(k) >= nv)
        throw GltfError(path + ": a triangle names vertex " + std::to_string(k) + " of " +
                        std::to_string(nv));
  const bool map = !asset.normal_map.empty();
  if (map && asset.normal_map.channels() != 3 && asset.normal_map.channels() != 4)
    throw GltfError(path + ": a normal map needs 3 or 4 channels, got " +
                    std::to_string(asset.normal_map.channels()));
  // With tangents, the vertices whose corners disagree are split (tangent_split): vertex k of
  // the file is mesh vertex source(k).
  TangentSplit split;
  const bool tangents = !mesh.corner_tangents.empty();
  if (tangents) {
    if (mesh.normals.empty())
      throw GltfError(path + ": tangents need normals (glTF's TANGENT requires NORMAL)");
    split = tangent_split(mesh);
  }
  const std::size_t n = tangents ? split.vertex.size() : nv;
  const auto source = [&](std::size_t k) {
    return tangents ? static_cast<std::size_t>(split.vertex[k]) : k;
  };
  const std::vector<std::array<int, 3>>& triangles = tangents ? split.triangles : mesh.triangles;
  for (std::size_t i = 0; i < nv; ++i) {
    const auto finite = [&](const auto& v, const char* what) {
      if (!v.allFinite())
        throw GltfError(path + ": " + what + " of vertex " + std::to_string(i) + " is not finite");
    };
    finite(mesh.positions[i], "the position");
    if (!mesh.normals.empty()) finite(mesh.normals[i], "the normal");
    if (!mesh.uvs.empty()) finite(mesh.uvs[i], "the texture coordinate");
  }
  for (std::size_t k = 0; k < split.tangents.size(); ++k)
    if (!split.tangents[k].allFinite())
      throw GltfError(path + ": the tangent of vertex " + std::to_string(k) + " is not finite");
  // What is held at once besides the mesh: the buffer, the PNG and the serialized file (about
  // twice the buffer).
  const std::size_t per_vertex =
      4 * (3 + (mesh.normals.empty() ? 0 : 3) + (mesh.uvs.empty() ? 0 : 2) + (tangents ? 4 : 0));
  const std::size_t image = map ? static_cast<std::size_t>(asset.normal_map.width()) *
                                      static_cast<std::size_t>(asset.normal_map.height()) * 3 *
                                      static_cast<std::size_t>(asset.normal_map_bits / 8)
                                : 0;
  const std::size_t buffer = per_vertex * n + 12 * triangles.size() + image;
  check_memory(3 * buffer, path + ": a glTF file of " + std::to_string(n) + " vertices and " +
                               std::to_string(triangles.size()) + " triangles");

  // The PNG first: its size completes the buffer's, which is then reserved once.
  std::vector<unsigned char> png;
  if (map) {
    if (asset.normal_map.channels() == 3) {
      png = encode_png(asset.normal_map, asset.normal_map_bits, path);
    } else {  // the alpha channel carries nothing for a normal map
      const Image& a = asset.normal_map;
      Image rgb(a.width(), a.height(), 3);
      for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
          for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = a.at(x, y, c);
      png = encode_png(rgb, asset.normal_map_bits, path);
    }
  }
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = std::string("wrinkle ") + version();
  m.buffers.resize(1);
  detail::reserve_populated(m.buffers[0].data,
                            per_vertex * n + 12 * triangles.size() + png.size() + 32);
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = add_floats(m, n, 3, true, [&](std::size_t k, float* x) {
    const Vec3& p = mesh.positions[source(k)];
    for (int c = 0; c < 3; ++c) x[c] = static_cast<float>(p[c]);
  });
  if (!mesh.normals.empty())
    prim.attributes["NORMAL"] = add_floats(m, n, 3, false, [&](std::size_t k, float* x) {
      const Vec3 u = mesh.normals[source(k)].normalized();  // glTF: unit length
      for (int c = 0; c < 3; ++c) x[c] = static_cast<float>(u[c]);
    });
  if (!mesh.uvs.empty())
    prim.attributes["TEXCOORD_0"] = add_floats(m, n, 2, false, [&](std::size_t k, float* x) {
      const Vec2& uv = mesh.uvs[source(k)];
      x[0] = static_cast<float>(uv.x());
      x[1] = static_cast<float>(1 - uv.y());  // glTF's origin is the top left
    });
  if (tangents)
    prim.attributes["TANGENT"] = add_floats(m, n, 4, false, [&](std::size_t k, float* x) {
      // xyz unit, w ±1 (glTF). w is written as read_gltf reads it: as given, the convention
      // in which glTF's sample models (NormalTangentTest) decode right.
      const Vec3 t = split.tangents[k].head<3>().normalized();
      for (int c = 0; c < 3; ++c) x[c] = static_cast<float>(t[c]);
      x[3] = split.tangents[k].w() < 0 ? -1.0f : 1.0f;
    });
  {
    tinygltf::Accessor a;
    a.bufferView = add_view(m, 12 * triangles.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER,
                            [&](unsigned char* p) {
                              for (std::size_t i = 0; i < triangles.size(); ++i) {
                                std::uint32_t t[3];
                                for (std::size_t c = 0; c < 3; ++c)
                                  t[c] = static_cast<std::uint32_t>(triangles[i][c]);
                                std::memcpy(p + 12 * i, t, 12);
                              }
                            });
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = 3 * triangles.size();
    m.accessors.push_back(a);
    prim.indices = static_cast<int>(m.accessors.size()) - 1;
  }
  tinygltf::Material mat;
  mat.name = asset.name;
  mat.pbrMetallicRoughness.baseColorFactor = {asset.base_color[0], asset.base_color[1],
                                              asset.base_color[2], asset.base_color[3]};
  mat.pbrMetallicRoughness.metallicFactor = asset.metallic;
  mat.pbrMetallicRoughness.roughnessFactor = asset.roughness;
  if (map) {
    tinygltf::Image im;
    im.name = asset.name + "_normal";
    im.mimeType = "image/png";
    im.bufferView = add_view(m, png.size(), 0,
                             [&](unsigned char* p) { std::memcpy(p, png.data(), png.size()); });
    m.images.push_back(im);
    tinygltf::Sampler smp;
    smp.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    smp.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    m.samplers.push_back(smp);
    tinygltf::Texture tex;
    tex.source = 0, tex.sampler = 0;
    m.textures.push_back(tex);
    mat.normalTexture.index = 0;
  }
  m.materials.push_back(mat);
  prim.material = 0;
  tinygltf::Mesh me;
  me.name = asset.name;
  me.primitives.push_back(prim);
  m.meshes.push_back(me);
  tinygltf::Node node;
  node.name = asset.name;
  node.mesh = 0;
  m.nodes.push_back(node);
  m.scenes.resize(1);
  m.scenes[0].nodes = {0};
  m.defaultScene = 0;
  m.buffers[0].data.resize((m.buffers[0].data.size() + 3) / 4 * 4, 0);

  detail::write_atomically<GltfError>(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw GltfError(path + ": cannot create (is the folder writable?)");
    tinygltf::TinyGLTF w;
    if (!w.WriteGltfSceneToStream(&m, out, ext == "gltf", ext == "glb"))
      throw GltfError(path + ": tinygltf could not write the file");
    out.close();
    if (!out) throw GltfError(path + ": write failed (disk full?)");
  });
}

}  // namespace wrinkle::scene
