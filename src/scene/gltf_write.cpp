// glTF 2.0 export through tinygltf: one mesh, one node, one material with an optional
// normalTexture (include/wrinkle/scene/gltf.hpp).
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <tiny_gltf.h>

#include "../core/detail/atomic_write.hpp"
#include "../core/detail/path.hpp"
#include "wrinkle/core/limits.hpp"
#include "wrinkle/core/version.hpp"
#include "wrinkle/scene/gltf.hpp"

namespace wrinkle::scene {
namespace {

// Appends `bytes` to buffer 0 as a new buffer view (4-byte aligned, as accessors need);
// returns its index.
int add_view(tinygltf::Model& m, const void* data, std::size_t bytes, int target) {
  std::vector<unsigned char>& b = m.buffers[0].data;
  while (b.size() % 4) b.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = b.size();
  v.byteLength = bytes;
  v.target = target;
  b.resize(b.size() + bytes);
  std::memcpy(b.data() + v.byteOffset, data, bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

// An accessor over `count` float vectors of `dim` components.
int add_floats(tinygltf::Model& m, const std::vector<float>& x, int dim, bool bounds) {
  tinygltf::Accessor a;
  a.bufferView = add_view(m, x.data(), x.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = dim == 2 ? TINYGLTF_TYPE_VEC2 : dim == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
  a.count = x.size() / static_cast<std::size_t>(dim);
  if (bounds) {  // POSITION must have min and max (of the stored floats)
    a.minValues.assign(static_cast<std::size_t>(dim), std::numeric_limits<double>::infinity());
    a.maxValues.assign(static_cast<std::size_t>(dim), -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::size_t c = i % static_cast<std::size_t>(dim);
      a.minValues[c] = std::min(a.minValues[c], static_cast<double>(x[i]));
      a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(x[i]));
    }
  }
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

}  // namespace

void write_gltf(const std::string& path, const GltfExport& asset) {
  const std::string ext = detail::lower_extension(path);
  if (ext != "gltf" && ext != "glb")
    throw GltfError(path + ": unknown glTF extension '." + ext + "' (expected .gltf or .glb)");
  TriangleMesh mesh = asset.mesh;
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
  std::vector<Eigen::Vector4d> tangents;
  if (!mesh.corner_tangents.empty()) {
    if (mesh.normals.empty())
      throw GltfError(path + ": tangents need normals (glTF's TANGENT requires NORMAL)");
    tangents = split_by_tangents(mesh);
  }
  const std::size_t n = mesh.positions.size();
  // What is held at once: the float attributes, the indices, the PNG, tinygltf's copy of the
  // buffer and the serialized file (about three times the buffer).
  const double values = 3.0 + (mesh.normals.empty() ? 0 : 3) + (mesh.uvs.empty() ? 0 : 2) +
                        (tangents.empty() ? 0 : 4);
  const double image = map ? static_cast<double>(asset.normal_map.width()) *
                                 asset.normal_map.height() * 3 * (asset.normal_map_bits / 8)
                           : 0.0;
  check_memory(
      static_cast<std::size_t>(4 * (4.0 * values * static_cast<double>(n) +
                                    12.0 * static_cast<double>(mesh.triangles.size()) + image)),
      path + ": a glTF file of " + std::to_string(n) + " vertices and " +
          std::to_string(mesh.triangles.size()) + " triangles");

  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = std::string("wrinkle ") + version();
  m.buffers.resize(1);
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  std::vector<float> f;
  const auto finite = [&](const auto& v, const char* what, std::size_t i) {
    if (!v.allFinite())
      throw GltfError(path + ": " + what + " of vertex " + std::to_string(i) + " is not finite");
  };
  f.reserve(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    finite(mesh.positions[i], "the position", i);
    for (int c = 0; c < 3; ++c) f.push_back(static_cast<float>(mesh.positions[i][c]));
  }
  prim.attributes["POSITION"] = add_floats(m, f, 3, true);
  if (!mesh.normals.empty()) {
    f.clear();
    for (std::size_t i = 0; i < n; ++i) {
      finite(mesh.normals[i], "the normal", i);
      const Vec3 u = mesh.normals[i].normalized();  // glTF: unit length
      for (int c = 0; c < 3; ++c) f.push_back(static_cast<float>(u[c]));
    }
    prim.attributes["NORMAL"] = add_floats(m, f, 3, false);
  }
  if (!mesh.uvs.empty()) {
    f.clear();
    for (std::size_t i = 0; i < n; ++i) {
      finite(mesh.uvs[i], "the texture coordinate", i);
      f.push_back(static_cast<float>(mesh.uvs[i].x()));
      f.push_back(static_cast<float>(1 - mesh.uvs[i].y()));  // glTF's origin is the top left
    }
    prim.attributes["TEXCOORD_0"] = add_floats(m, f, 2, false);
  }
  if (!tangents.empty()) {
    f.clear();
    for (std::size_t i = 0; i < n; ++i) {
      finite(tangents[i], "the tangent", i);
      // xyz unit, w ±1 (glTF). w is written as read_gltf reads it: as given, the convention
      // in which glTF's sample models (NormalTangentTest) decode right.
      const Vec3 t = tangents[i].head<3>().normalized();
      for (int c = 0; c < 3; ++c) f.push_back(static_cast<float>(t[c]));
      f.push_back(tangents[i].w() < 0 ? -1.0f : 1.0f);
    }
    prim.attributes["TANGENT"] = add_floats(m, f, 4, false);
  }
  {
    std::vector<std::uint32_t> idx;
    idx.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles)
      for (const int k : t) idx.push_back(static_cast<std::uint32_t>(k));
    tinygltf::Accessor a;
    a.bufferView = add_view(m, idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = idx.size();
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
    Image rgb = asset.normal_map;
    if (rgb.channels() == 4) {  // the alpha channel carries nothing for a normal map
      Image three(rgb.width(), rgb.height(), 3);
      for (int y = 0; y < rgb.height(); ++y)
        for (int x = 0; x < rgb.width(); ++x)
          for (int c = 0; c < 3; ++c) three.at(x, y, c) = rgb.at(x, y, c);
      rgb = std::move(three);
    }
    const std::vector<unsigned char> png = encode_png(rgb, asset.normal_map_bits, path);
    tinygltf::Image im;
    im.name = asset.name + "_normal";
    im.mimeType = "image/png";
    im.bufferView = add_view(m, png.data(), png.size(), 0);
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
