#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <catch2/catch.hpp>
#include <unistd.h>

#include "test_common.hpp"

using namespace wrinkle;

namespace {
std::string data(const std::string& f) { return std::string(WRINKLE_TEST_DATA) + "/" + f; }
}  // namespace

TEST_CASE("OBJ, OFF and PLY cubes read the same", "[mesh]") {
  const ControlMesh obj = read_control_mesh(data("cube.obj"));
  const ControlMesh off = read_control_mesh(data("cube.off"));
  const ControlMesh ply = read_control_mesh(data("cube.ply"));
  for (const ControlMesh* m : {&obj, &off, &ply}) {
    CHECK(m->vertex_count() == 8);
    CHECK(m->face_count() == 6);
    CHECK(m->face_vertices == obj.face_vertices);
    for (int i = 0; i < 8; ++i) CHECK(m->positions[i] == obj.positions[i]);
  }
}

TEST_CASE("A binary PLY with a CRLF header reads as the ASCII one", "[mesh]") {
  // OpenMesh seeks 14 bytes past the last header word when "\r\n" follows it: the header check
  // must agree with it here, not only on "\n" files.
  const ControlMesh ascii = read_control_mesh(data("cube.ply"));
  const ControlMesh binary = read_control_mesh(data("cube_binary_crlf.ply"));
  CHECK(binary.face_vertices == ascii.face_vertices);
  CHECK(binary.face_sizes == ascii.face_sizes);
  CHECK(binary.positions == ascii.positions);
}

TEST_CASE("OFF and PLY faces of more than 1024 vertices are refused before OpenMesh",
          "[mesh][limits]") {
  // OpenMesh's importer compares every pair of a face's vertices: a 65,535-gon took seconds.
  const std::string dir = std::filesystem::temp_directory_path().string() + "/wrinkle_face_" +
                          std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  for (const int n : {1024, 1025}) {
    std::ofstream off(dir + "/f.off"), ply(dir + "/f.ply");
    off << "OFF\n" << n << " 1 0\n";
    ply << "ply\nformat ascii 1.0\nelement vertex " << n
        << "\nproperty float x\nproperty float y\nproperty float z\n"
        << "element face 1\nproperty list uint16 int vertex_indices\nend_header\n";
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      off << std::cos(a) << ' ' << std::sin(a) << " 0\n";
      ply << std::cos(a) << ' ' << std::sin(a) << " 0\n";
    }
    off << n, ply << n;
    for (int i = 0; i < n; ++i) off << ' ' << i, ply << ' ' << i;
    off << '\n', ply << '\n';
    off.close(), ply.close();
    INFO("a face of " << n << " vertices");
    if (n == 1024) {
      CHECK(read_control_mesh(dir + "/f.off").face_sizes == std::vector<int>{1024});
      CHECK(read_control_mesh(dir + "/f.ply").face_sizes == std::vector<int>{1024});
    } else {
      CHECK_THROWS_WITH(read_control_mesh(dir + "/f.off"),
                        Catch::Contains("OFF face 1 (counting from 1) has 1025 vertices; OFF and "
                                        "PLY faces may have at most 1024"));
      CHECK_THROWS_WITH(read_control_mesh(dir + "/f.ply"),
                        Catch::Contains("PLY face 1 (counting from 1): a face of 1025 vertices"));
    }
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("OBJ texture coordinates are welded per corner, tags become creases and corners",
          "[mesh]") {
  const ControlMesh grid = read_control_mesh(data("grid.obj"));
  CHECK(grid.face_count() == 25);
  REQUIRE(grid.has_uvs());
  CHECK(grid.uvs.size() == 36);  // 100 corners share 36 distinct values
  CHECK(grid.face_uvs.size() == 100);
  CHECK(grid.uvs[static_cast<std::size_t>(grid.face_uvs[2])].isApprox(
      Vec2(0.2, 0.2)));  // face 0, corner (1, 1)
  const ControlMesh c = read_control_mesh(data("creased.obj"));
  REQUIRE(c.creases.size() == 3);
  CHECK(c.creases[2].v0 == 6);
  CHECK(c.creases[2].v1 == 7);
  CHECK(c.creases[2].sharpness == 10.0);
  REQUIRE(c.corners.size() == 1);
  CHECK(c.corners[0].vertex == 0);
}

TEST_CASE("Bad meshes are refused with the file and the problem named", "[mesh]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bad/nan.obj", "not finite"},
      {"bad/two_vertices.obj", "has 2 vertices"},
      {"bad/repeated_vertex.obj",
       "repeated_vertex.obj:5: face 1 (counting from 1) repeats vertex 2 (counting from 1, as OBJ "
       "numbers them)"},
      {"bad/nonmanifold_edge.obj",
       "nonmanifold_edge.obj:8: face 3 (counting from 1): edge 1-2 (vertices counting from 1, as "
       "OBJ numbers them) is used twice in the same direction (faces 1 (line 6) and 3 (line 8)"},
      {"bad/index_out_of_range.obj", "index 7 out of range"},
      {"bad/truncated.obj", "vertex needs three numbers"},
      {"bad/truncated.ply",
       "PLY vertex 5 (counting from 1): the body ends or holds a malformed number"},
      {"bad/repeated_vertex.off", "could not be added"},
      {"bad/garbage.ply", "the first line must be 'ply'"},
      // Headers OpenMesh would have trusted (found by fuzzing: gigabyte reservations, endless loops).
      {"bad/huge_count.off", "declares 1000000000 vertices, more than the file's"},
      // A face line with one token too many: OpenMesh reads faces token by token, so "-1" became
      // the next face's vertex count, 4294967295 (it pushed indices for minutes).
      {"bad/token_valence.off",
       "OFF face 2 (counting from 1) declares 4294967295 vertices, more than the rest of the file"},
      {"bad/binary.off", "binary OFF is not supported"},
      // "NOFF" and nothing else: OpenMesh's counts stayed uninitialized (it reserved gigabytes).
      {"bad/no_counts.off", "truncated or malformed OFF (missing vertex and face counts)"},
      {"bad/token_valence.ply", "PLY face 2 (counting from 1): a list of 4294967295 values"},
      {"bad/binary_list.ply", "PLY face 1 (counting from 1): a list of -1 values"},
      {"bad/stray_word.ply", "'property float y face' has 4 words, not 3"},
      // "6-1" is one word but two numbers to OpenMesh's `>>`: every later count shifted (fuzzing).
      {"bad/split_token.ply",
       "PLY face 4 (counting from 1): the body ends or holds a malformed number"},
      {"bad/two_formats.ply", "more than one format line"},
      // OBJ tag counts beyond the line's arguments (asked for 4 GB; found by fuzzing).
      {"bad/huge_tag.obj", "malformed tag counts"},
      {"bad/no_end_header.ply", "end_header missing"},
      {"bad/bad_property.ply", "malformed property"},
      {"bad/property_first.ply", "property before any element"},
      // Properties OpenMesh 9.0 reads otherwise than declared (PLYReader.cc; each file checked
      // against the library): a binary short z is read as zero bytes, so the next count came from
      // the wrong bytes and it pushed 1.3e9 indices (found by fuzzing).
      {"bad/binary_short_z.ply", "vertex property 'z' is short; binary coordinates"},
      {"bad/short_coordinates.ply", "vertex property 'x' is short; binary coordinates"},
      {"bad/double_color.ply", "vertex property 'red' is double; colors must be float or integers"},
      {"bad/face_texcoord_list.ply", "face property 'texcoord' is a list"},
      {"bad/type_name.ply", "property name 'float' is a type name"},
      {"bad/list_count_type.ply",
       "has count type uint (OpenMesh reads uchar, uint8, uint16 or int)"},
      // A third face on edge 0-1: OpenMesh attaches it to copies of its vertices, and its PLY
      // reader mutes the message that said so (this file was accepted, 5 vertices read as 8).
      {"bad/nonmanifold.ply",
       "face 3 (counting from 1) has an edge already used by another face in the same direction"},
      {"bad/nonmanifold.off",
       "face 3 (counting from 1) has an edge already used by another face in the same direction"},
      // Five words but no list: OpenMesh read "property" as the next keyword (fuzzing).
      {"bad/list_word.ply", "'property float z list property' has 5 words, not 3"},
      // OpenMesh takes the three words after "ply" as the format: this ASCII file became binary.
      {"bad/comment_first.ply", "the format line must follow 'ply'"},
      // OpenMesh seeks 12 bytes past the last header word: one byte late after a comment.
      {"bad/late_comment.ply", "OpenMesh would start the binary body at byte 199, not 198"},
      {"bad/unknown.stl", "unknown mesh format"},
      {"bad/does_not_exist.obj", "cannot open"},
  };
  for (const auto& [file, message] : cases) {
    INFO(file);
    CHECK_THROWS_WITH(read_control_mesh(data(file)),
                      Catch::Contains(file) && Catch::Contains(message));
  }
}

TEST_CASE("Control-mesh coordinates beyond the parameter range are refused", "[mesh][limits]") {
  ControlMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1e30, 0)};
  m.face_sizes = {3};
  m.face_vertices = {0, 1, 2};
  CHECK_NOTHROW(validate_control_mesh(m, "tri.obj"));  // 1e30 itself is in range
  m.positions[2].y() = 2e30;
  CHECK_THROWS_WITH(
      validate_control_mesh(m, "tri.obj"),
      Catch::Contains(
          "tri.obj: vertex 2 (counting from 0) has a coordinate of magnitude over 1e30"));
}

TEST_CASE("Mesh messages give the file's line and say how they count", "[mesh][issue15]") {
  // Issue 15.5: messages numbered vertices and faces from 0 where OBJ users count from 1, and
  // "texture coordinates per corner mismatch" named no face.
  ControlMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  m.face_sizes = {3, 3};
  m.face_vertices = {0, 1, 2, 1, 3, 2};
  m.uvs = {Vec2(0, 0), Vec2(1, 0)};
  m.face_uvs = {0, 1, 0, 1, 1};
  CHECK_THROWS_WITH(validate_control_mesh(m, "quad"),
                    Catch::Equals("quad: 5 texture-coordinate indices (face_uvs) for 6 face "
                                  "corners (face_vertices): one per corner is needed"));
  m.face_uvs = {0, 1, 0, 1, 1, 2};
  CHECK_THROWS_WITH(validate_control_mesh(m, "quad"),
                    Catch::Equals("quad: face 2 (counting from 1), corner 3: texture index 2 out "
                                  "of range (0-based, 2 texture coordinates)"));
  // The same mesh as an OBJ: the face's line, vertices as OBJ numbers them.
  m.face_lines = {7, 9};
  m.file_index_base = 1;
  m.face_uvs.clear(), m.uvs.clear();
  m.face_vertices = {0, 1, 2, 1, 3, 4};
  CHECK_THROWS_WITH(
      validate_control_mesh(m, "quad.obj"),
      Catch::Equals("quad.obj:9: face 2 (counting from 1): vertex 5 (counting from 1, as OBJ "
                    "numbers them) out of range (the mesh has 4 vertices)"));
  // Read from a file, the line is the file's.
  const ControlMesh obj = read_control_mesh(data("cube.obj"));
  REQUIRE(obj.face_lines.size() == 6);
  CHECK(obj.face_lines[0] == 10);
  CHECK(obj.file_index_base == 1);
  CHECK(read_control_mesh(data("cube.off")).file_index_base == 0);
}

TEST_CASE("Concurrent OFF/PLY reads leave the standard streams alone", "[mesh][issue15]") {
  // Issue 15.7: OpenMesh's messages were silenced by pointing std::cerr/std::clog at a local
  // stream with no guard: two threads reading meshes raced on them, and the one finishing last
  // restored the other's dead stream.
  std::streambuf* const cerr_buf = std::cerr.rdbuf();
  std::streambuf* const clog_buf = std::clog.rdbuf();
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 40; ++k) {
        try {
          const ControlMesh m = read_control_mesh(data((t + k) % 2 ? "cube.off" : "cube.ply"));
          if (m.face_count() != 6 || m.vertex_count() != 8) ++wrong;
        } catch (...) {
          ++wrong;
        }
        try {  // a refused file: OpenMesh complains, the caller gets a MeshError
          read_control_mesh(data("bad/nonmanifold.off"));
          ++wrong;
        } catch (const MeshError&) {
        }
      }
    });
  for (auto& th : threads) th.join();
  CHECK(wrong == 0);
  CHECK(std::cerr.rdbuf() == cerr_buf);
  CHECK(std::clog.rdbuf() == clog_buf);
}
