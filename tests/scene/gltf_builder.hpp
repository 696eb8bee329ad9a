// glTF files built in code for the tests (tinygltf's writer): buffer views, accessors, a
// per-process temporary path and the writer call. Every view starts 4-byte aligned.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <tiny_gltf.h>
#include <unistd.h>

namespace wrinkle::test {

/// Appends `bytes` bytes to buffer 0 as a new buffer view; returns its index.
inline int add_view(tinygltf::Model& m, const void* data, std::size_t bytes) {
  tinygltf::Buffer& b = m.buffers[0];
  while (b.data.size() % 4) b.data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = b.data.size();
  view.byteLength = bytes;
  b.data.resize(b.data.size() + bytes);
  std::memcpy(b.data.data() + view.byteOffset, data, bytes);
  m.bufferViews.push_back(view);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

/// An accessor over floats of `type` (TINYGLTF_TYPE_SCALAR, _VEC2, …) in a new view.
inline int add_floats(tinygltf::Model& m, const std::vector<float>& x, int type) {
  tinygltf::Accessor a;
  a.bufferView = add_view(m, x.data(), x.size() * 4);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = x.size() / static_cast<std::size_t>(type == TINYGLTF_TYPE_SCALAR ? 1 : type);
  if (type == TINYGLTF_TYPE_VEC3) a.minValues = {-9, -9, -9}, a.maxValues = {9, 9, 9};
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

/// An accessor over 16-bit indices in a new view.
inline int add_indices(tinygltf::Model& m, const std::vector<std::uint16_t>& x) {
  tinygltf::Accessor a;
  a.bufferView = add_view(m, x.data(), x.size() * 2);
  a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = x.size();
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

/// <temp>/wrinkle_<pid>_<name>: a file of this test process.
inline std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("wrinkle_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

/// Writes `m` with embedded buffers and images: binary for .glb, pretty JSON otherwise.
inline void write_gltf(const tinygltf::Model& m, const std::string& path) {
  tinygltf::TinyGLTF w;
  const bool glb = path.ends_with(".glb");
  REQUIRE(w.WriteGltfSceneToFile(&m, path, true, true, !glb, glb));
}

}  // namespace wrinkle::test
