// glTF 2.0 import (issue 17, point 3): files made here with tinygltf's writer, read back.
#include <cstring>
#include <filesystem>

#include <catch2/catch.hpp>
#include <tiny_gltf.h>
#include <unistd.h>

#include "gltf_builder.hpp"
#include "test_common.hpp"

using namespace wrinkle;

namespace {

// A unit quad in z = 0 (normal +z, uv = (x, y) in glTF's top-left convention), indexed, as
// mesh 0; the same quad as two non-indexed triangles as mesh 1. Node 0 (translated by (0, 0, 5))
// holds mesh 0 and has node 1 as child, which holds mesh 1, rotated 90° about +x and scaled by
// (−1, 1, 1) (a mirror: its winding turns over).
tinygltf::Model quad_model() {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.resize(1);
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<float> n = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::vector<float> t = {0, 0, 1, 0, 1, 1, 0, 1};
  tinygltf::Primitive indexed;
  indexed.mode = TINYGLTF_MODE_TRIANGLES;
  indexed.attributes["POSITION"] = test::add_floats(m, p, TINYGLTF_TYPE_VEC3);
  indexed.attributes["NORMAL"] = test::add_floats(m, n, TINYGLTF_TYPE_VEC3);
  indexed.attributes["TEXCOORD_0"] = test::add_floats(m, t, TINYGLTF_TYPE_VEC2);
  indexed.indices = test::add_indices(m, {0, 1, 2, 0, 2, 3});
  std::vector<float> lp, ln, lt;
  for (const int k : {0, 1, 2, 0, 2, 3}) {
    for (int c = 0; c < 3; ++c) lp.push_back(p[3 * k + c]), ln.push_back(n[3 * k + c]);
    for (int c = 0; c < 2; ++c) lt.push_back(t[2 * k + c]);
  }
  tinygltf::Primitive loose;
  loose.mode = TINYGLTF_MODE_TRIANGLES;
  loose.attributes["POSITION"] = test::add_floats(m, lp, TINYGLTF_TYPE_VEC3);
  loose.attributes["NORMAL"] = test::add_floats(m, ln, TINYGLTF_TYPE_VEC3);
  loose.attributes["TEXCOORD_0"] = test::add_floats(m, lt, TINYGLTF_TYPE_VEC2);
  m.meshes.resize(2);
  m.meshes[0].primitives.push_back(indexed);
  m.meshes[1].primitives.push_back(loose);
  m.nodes.resize(2);
  m.nodes[0].mesh = 0;
  m.nodes[0].translation = {0, 0, 5};
  m.nodes[0].children = {1};
  m.nodes[1].mesh = 1;
  m.nodes[1].rotation = {std::sin(kPi / 4), 0, 0, std::cos(kPi / 4)};  // 90° about +x
  m.nodes[1].scale = {-1, 1, 1};
  m.scenes.resize(1);
  m.scenes[0].nodes = {0};
  m.defaultScene = 0;
  return m;
}

}  // namespace

TEST_CASE("glTF import: node transforms, indexed and loose triangles, .gltf and .glb alike",
          "[gltf][issue17]") {
  const std::string gltf = test::temp_path("quad.gltf"), glb = test::temp_path("quad.glb");
  test::write_gltf(quad_model(), gltf);
  test::write_gltf(quad_model(), glb);
  const GltfAsset a = read_gltf(gltf), b = read_gltf(glb);
  REQUIRE(a.primitives.size() == 2);
  REQUIRE(b.primitives.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(a.primitives[i].mesh.positions == b.primitives[i].mesh.positions);
    CHECK(a.primitives[i].mesh.triangles == b.primitives[i].mesh.triangles);
  }
  const TriangleMesh& q = a.primitives[0].mesh;
  CHECK(a.primitives[0].where == "meshes[0].primitives[0]");
  CHECK(q.positions[2] == Vec3(1, 1, 5));  // translated
  CHECK(q.normals[2] == Vec3(0, 0, 1));
  CHECK(q.uvs[1] == Vec2(1, 1));  // glTF (1, 0), top right: (u, 1 − v)
  CHECK(q.triangles == std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}});
  // The child: x mirrored, then rotated 90° about x (y → z), then translated by the parent.
  const TriangleMesh& c = a.primitives[1].mesh;
  CHECK(c.positions.size() == 6);
  CHECK(c.positions[1].isApprox(Vec3(-1, 0, 5)));
  CHECK(c.positions[2].isApprox(Vec3(-1, 0, 6)));
  CHECK(c.normals[0].isApprox(Vec3(0, -1, 0)));  // +z → −y under the rotation
  // Mirrored: the winding is reversed, so the geometric normal still agrees with the normal.
  const Vec3 g = (c.positions[static_cast<std::size_t>(c.triangles[0][1])] -
                  c.positions[static_cast<std::size_t>(c.triangles[0][0])])
                     .cross(c.positions[static_cast<std::size_t>(c.triangles[0][2])] -
                            c.positions[static_cast<std::size_t>(c.triangles[0][0])]);
  CHECK(g.dot(c.normals[0]) > 0);
  // As a surface: 4 triangles, shaded, and MikkTSpace welds the loose copy.
  const SurfaceSet s = make_surface_set(R"({"type":"mesh","path":")" + glb + "\"}");
  CHECK(s.face_count() == 4);
  CHECK(s.face(3).shaded());
  std::filesystem::remove(gltf), std::filesystem::remove(glb);
}

TEST_CASE("Malformed glTF files are refused, naming the file and the JSON path",
          "[gltf][issue17]") {
  const std::string path = test::temp_path("bad.gltf");
  {  // an accessor that claims more positions than its buffer view holds
    tinygltf::Model m = quad_model();
    m.accessors[0].count = 1000;
    test::write_gltf(m, path);
    CHECK_THROWS_WITH(read_gltf(path),
                      Catch::Matchers::Contains("bad.gltf: meshes[0].primitives[0].attributes."
                                                "POSITION (accessors[0]): 1000 elements of 12 "
                                                "bytes") &&
                          Catch::Matchers::Contains("run past buffer view 0 (48 bytes)"));
  }
  {  // fewer normals than positions
    tinygltf::Model m = quad_model();
    m.accessors[1].count = 3;
    test::write_gltf(m, path);
    CHECK_THROWS_WITH(read_gltf(path),
                      Catch::Matchers::Contains("attributes.NORMAL: 3 elements for 4 positions"));
  }
  {  // wrong accessor type
    tinygltf::Model m = quad_model();
    m.meshes[0].primitives[0].attributes["NORMAL"] =
        m.meshes[0].primitives[0].attributes["TEXCOORD_0"];
    test::write_gltf(m, path);
    CHECK_THROWS_WITH(read_gltf(path), Catch::Matchers::Contains("attributes.NORMAL") &&
                                           Catch::Matchers::Contains("is VEC2, not VEC3"));
  }
  {  // an index past the vertices
    tinygltf::Model m = quad_model();
    test::write_gltf(m, path);
    tinygltf::Model n = m;
    const int ia = m.meshes[0].primitives[0].indices;
    const tinygltf::BufferView& v = n.bufferViews[static_cast<std::size_t>(
        n.accessors[static_cast<std::size_t>(ia)].bufferView)];
    n.buffers[0].data[v.byteOffset] = 9;
    test::write_gltf(n, path);
    CHECK_THROWS_WITH(read_gltf(path),
                      Catch::Matchers::Contains("meshes[0].primitives[0].indices") &&
                          Catch::Matchers::Contains("index 0 = 9"));
  }
  {  // a node cycle
    tinygltf::Model m = quad_model();
    m.nodes[1].children = {0};
    test::write_gltf(m, path);
    CHECK_THROWS_WITH(read_gltf(path),
                      Catch::Matchers::Contains("nodes[0]") && Catch::Matchers::Contains("cycle"));
  }
  CHECK_THROWS_AS(read_gltf(test::temp_path("missing.glb")), GltfError);
  CHECK_THROWS_WITH(
      make_surface_set(R"({"type":"mesh","path":")" + test::temp_path("missing.glb") + "\"}"),
      Catch::Matchers::Contains("missing.glb"));
  std::filesystem::remove(path);
}
