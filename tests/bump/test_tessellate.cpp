#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <tuple>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

namespace {
std::string data(const std::string& f) { return std::string(WRINKLE_TEST_DATA) + "/" + f; }
std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("wrinkle_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}
}  // namespace

TEST_CASE("Tessellation: counts, parameters, positions and orientation", "[tessellate]") {
  const SurfaceSet sphere = make_surface_set(R"({"type":"sphere","radius":2})");
  TessellateOptions o;
  o.resolution = 12;
  o.weld = false;  // every face its own vertices, each exactly its own evaluation
  const Tessellation t = tessellate(sphere, o);
  CHECK(t.mesh.positions.size() == 13 * 13);
  CHECK(t.mesh.triangles.size() == 2 * 12 * 12);
  for (std::size_t k = 0; k < t.mesh.positions.size(); ++k) {
    CHECK(t.mesh.positions[k] == sphere.face(0).eval(t.parameter[k].x(), t.parameter[k].y()).p);
    CHECK(t.mesh.normals[k].norm() == Approx(1).epsilon(1e-14));
  }
  int outward = 0;
  for (const auto& tri : t.mesh.triangles) {
    const Vec3 &a = t.mesh.positions[tri[0]], &b = t.mesh.positions[tri[1]],
               &c = t.mesh.positions[tri[2]];
    const Vec3 g = (b - a).cross(c - a);
    if (g.norm() < 1e-12) continue;  // the pole rows' collapsed triangles
    if (g.dot(a + b + c) > 0)
      ++outward;
    else
      FAIL("inward triangle");
  }
  CHECK(outward >= 12 * 12 * 2 - 2 * 12);

  o.resolution = 10;
  o.resolution_v = 4;
  const Tessellation r = tessellate(sphere, o);
  CHECK(r.mesh.positions.size() == 11u * 5u);
  CHECK(r.mesh.triangles.size() == 2u * 10u * 4u);
  o.resolution_v = 0;

  const SurfaceSet ico = make_surface_set(R"({"type":"subdivision","scheme":"loop","mesh":")" +
                                          data("icosahedron.obj") + "\"}");
  o.resolution = 4;
  const Tessellation l = tessellate(ico, o);
  CHECK(l.mesh.positions.size() == 20u * 15u);  // (N+1)(N+2)/2 per triangle
  CHECK(l.mesh.triangles.size() == 20u * 16u);  // N² per triangle
  for (std::size_t k = 0; k < l.parameter.size(); ++k) CHECK(l.parameter[k].sum() <= 1.0);

  const auto bump = make_displacement(R"({"type":"constant","value":0.5})");
  o.resolution = 6;
  o.bump = bump;
  o.displace = true;
  const Tessellation d = tessellate(sphere, o);
  for (const Vec3& p : d.mesh.positions) CHECK(p.norm() == Approx(2.5).epsilon(1e-14));
}

TEST_CASE("Written OBJ and PLY meshes read back exactly, failed writes leave nothing",
          "[tessellate][mesh]") {
  const SurfaceSet torus =
      make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  TessellateOptions o;
  o.resolution = 5;
  const Tessellation t = tessellate(torus, o);
  for (const char* ext : {"obj", "ply"}) {
    const std::string path = temp(std::string("mesh.") + ext);
    write_triangle_mesh(path, t.mesh);
    const ControlMesh back = read_control_mesh(path);
    INFO(ext);
    REQUIRE(back.vertex_count() == static_cast<int>(t.mesh.positions.size()));
    // OBJ round-trips exactly (%.17g). PLY is written as doubles but read through OpenMesh,
    // whose PLY reader passes every coordinate through a float: exact to float precision only.
    for (std::size_t k = 0; k < t.mesh.positions.size(); ++k) {
      if (std::string(ext) == "obj")
        CHECK(back.positions[k] == t.mesh.positions[k]);
      else
        CHECK(back.positions[k] == t.mesh.positions[k].cast<float>().cast<double>());
    }
    REQUIRE(back.face_count() == static_cast<int>(t.mesh.triangles.size()));
    for (std::size_t f = 0; f < t.mesh.triangles.size(); ++f)
      for (int c = 0; c < 3; ++c) CHECK(back.face_vertices[3 * f + c] == t.mesh.triangles[f][c]);
    std::remove(path.c_str());
  }
  const std::string missing = "/nonexistent-folder/mesh.obj";
  CHECK_THROWS_WITH(write_triangle_mesh(missing, t.mesh), Catch::Contains(missing));
  CHECK_FALSE(std::filesystem::exists(missing));
  CHECK_THROWS_WITH(write_triangle_mesh(temp("mesh.stl"), t.mesh),
                    Catch::Contains("unknown mesh format"));
}

TEST_CASE("Tessellations and mesh files go through the memory budget",
          "[tessellate][limits][issue15]") {
  // Issue 15.6: `tessellate --resolution 4096` wrote 1.5 GB without a word.
  struct Restore {
    ~Restore() { set_memory_budget(0); }
  } restore;
  const SurfaceSet cube =
      make_surface_set(R"({"type":"subdivision","mesh":")" + data("cube.obj") + R"("})");
  const SurfaceSet loop = make_surface_set(R"({"type":"subdivision","mesh":")" +
                                           data("octahedron.obj") + R"(","scheme":"loop"})");
  const SurfaceSet torus =
      make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  for (const SurfaceSet* s : {&cube, &loop, &torus}) {
    TessellateOptions o;
    o.resolution = 7;
    o.weld = false;  // tessellation_size counts the vertices before welding
    o.resolution_v = s == &torus ? 5 : 0;
    const Tessellation t = tessellate(*s, o);
    const TessellationSize n = tessellation_size(*s, o);
    CHECK(n.vertices == t.mesh.positions.size());
    CHECK(n.triangles == t.mesh.triangles.size());
    // The file estimate bounds the file from above: PLY within its 512-byte header allowance,
    // OBJ within 1.6× (measured 1.19× on a 300² torus).
    for (const char* ext : {"obj", "ply"}) {
      const std::string path = temp(std::string("budget.") + ext);
      write_triangle_mesh(path, t.mesh);
      const double actual = static_cast<double>(std::filesystem::file_size(path));
      const double estimate =
          static_cast<double>(mesh_file_bytes(path, n.vertices, n.triangles, true, true));
      INFO(ext << ": " << actual << " bytes, estimated " << estimate);
      CHECK(estimate >= actual);
      CHECK(estimate <= (ext == std::string("ply") ? actual + 512 : 1.6 * actual));
      std::filesystem::remove(path);
    }
  }
  // Over the budget: refused before anything is made or written, with the figures.
  TessellateOptions big;
  big.resolution = 4096;
  CHECK_THROWS_WITH(tessellate(cube, big),
                    Catch::Contains("tessellate: 100712454 vertices and 201326592 triangles") &&
                        Catch::Contains("over the memory budget"));
  TessellateOptions o;
  o.resolution = 40;
  const Tessellation t = tessellate(torus, o);
  set_memory_budget(
      mesh_file_bytes("x.ply", t.mesh.positions.size(), t.mesh.triangles.size(), true, true) - 1);
  const std::string path = temp("over.ply");
  CHECK_THROWS_WITH(
      write_triangle_mesh(path, t.mesh),
      Catch::Contains("a mesh file of 1681 vertices") && Catch::Contains("over the memory budget"));
  CHECK(!std::filesystem::exists(path));
}

TEST_CASE("Welded tessellations: faces meet exactly, vertices merge where normal and UV agree",
          "[tessellate][issue18]") {
  // Two subdivision patches evaluate their common edge up to ~1e-15 apart; welding evaluates
  // each shared point once and gives every face that value, bit for bit.
  const auto pairs_within = [](const TriangleMesh& m, double tol, int& equal) {
    int close = 0;
    equal = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
      for (std::size_t j = i + 1; j < m.positions.size(); ++j)
        if ((m.positions[i] - m.positions[j]).norm() <= tol) {
          ++close;
          equal += m.positions[i] == m.positions[j];
        }
    return close;
  };
  TessellateOptions o;
  o.resolution = 4;
  // A grid with a continuous UV set: every shared point is one vertex.
  const SurfaceSet grid =
      make_surface_set(R"({"type":"subdivision","mesh":")" + data("grid.obj") + "\"}");
  const Tessellation g = tessellate(grid, o);
  CHECK(g.mesh.positions.size() == 21u * 21u);  // (5 · 4 + 1)²: 25 faces, 4 cells a side
  CHECK(g.mesh.triangles.size() == 25u * 32u);
  REQUIRE(g.triangle_face.size() == g.mesh.triangles.size());
  double moved = 0;
  for (std::size_t f = 0; f < g.mesh.triangles.size(); ++f)
    for (std::size_t c = 0; c < 3; ++c) {
      // Each corner is where its own face puts it, to the rounding of the two patches.
      const Vec2 q = g.corner_parameter[f][c];
      const Vec3 own = grid.face(g.triangle_face[f]).eval(q.x(), q.y()).p;
      moved = std::max(
          moved, (own - g.mesh.positions[static_cast<std::size_t>(g.mesh.triangles[f][c])]).norm());
      const Vec2 st = grid.face(g.triangle_face[f]).texture_coordinates(q.x(), q.y())->st;
      CHECK((st - g.mesh.uvs[static_cast<std::size_t>(g.mesh.triangles[f][c])])
                .cwiseAbs()
                .maxCoeff() <= 1e-12);
    }
  INFO("a weld moved a corner by " << moved);
  CHECK(moved > 0);      // the patches do disagree in the last bits...
  CHECK(moved < 1e-14);  // ... and by no more
  // Vertices are each their own face's evaluation where they were evaluated.
  for (std::size_t k = 0; k < g.mesh.positions.size(); ++k)
    CHECK(g.mesh.positions[k] ==
          grid.face(g.face[k]).eval(g.parameter[k].x(), g.parameter[k].y()).p);
  // A cube without UVs: one chart per face, so no vertex merges across faces, but the faces
  // meet exactly: every pair of points closer than 1e-9 is bit for bit one position.
  const SurfaceSet cube =
      make_surface_set(R"({"type":"subdivision","mesh":")" + data("cube.obj") + "\"}");
  const Tessellation c = tessellate(cube, o);
  CHECK(c.mesh.positions.size() == 6u * 25u);
  int equal = 0;
  const int close = pairs_within(c.mesh, 1e-9, equal);
  CHECK(close == 12 * 3 + 8 * 3);  // 3 inner points on each of 12 edges; 8 corners of 3 faces
  CHECK(equal == close);
  o.weld = false;
  const Tessellation loose = tessellate(cube, o);
  pairs_within(loose.mesh, 1e-9, equal);
  CHECK(equal < close);  // unwelded, the patches' own values disagree
  o.weld = true;
  // The torus's seam u = 0 / u = 1: one position, two UVs (0 and 1), so two vertices.
  const SurfaceSet torus =
      make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  const Tessellation t = tessellate(torus, o);
  CHECK(t.mesh.positions.size() == 25u);
  // 5 pairs across each seam (the corner's 4 pairs among them) and the corner's 2 diagonals
  CHECK(pairs_within(t.mesh, 1e-9, equal) == 5 + 5 + 2);
  CHECK(equal == 5 + 5 + 2);
}

TEST_CASE("A generated atlas puts each face's chart on whole texels inside its gutters",
          "[tessellate][issue18]") {
  const SurfaceSet cube =
      make_surface_set(R"({"type":"subdivision","mesh":")" + data("cube.obj") + "\"}");
  const Atlas a(cube, {64, 4});
  REQUIRE(a.kind() == Atlas::Kind::generated);
  // 6 faces: 3 columns of 21 texels, charts of 13 inside 4-texel gutters.
  const UVSample s = a.at(4, 0, 0), e = a.at(4, 1, 1);
  CHECK(s.st.x() * 64 == 21 + 4);
  CHECK(s.st.y() * 64 == 21 + 4);
  CHECK(e.st.x() * 64 == 21 + 4 + 13);
  CHECK(s.st_u.x() * 64 == 13);
  const SurfaceSet loop = make_surface_set(R"({"type":"subdivision","scheme":"loop","mesh":")" +
                                           data("octahedron.obj") + "\"}");
  CHECK(Atlas(loop).kind() == Atlas::Kind::generated);
  const SurfaceSet grid =
      make_surface_set(R"({"type":"subdivision","mesh":")" + data("grid.obj") + "\"}");
  CHECK(Atlas(grid).kind() == Atlas::Kind::surface);
  const SurfaceSet torus =
      make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  CHECK(Atlas(torus).kind() == Atlas::Kind::domain);
  CHECK_THROWS_WITH(Atlas(cube, {16, 4}), Catch::Contains("do not fit"));
}

namespace {
// The grid tessellation as it was built before rows were filled in parallel: vertex by vertex
// and triangle by triangle through an index map (the reference of the test below).
Tessellation serial_grid(const SurfaceSet& s, int N, int resolution_v) {
  Tessellation t;
  const bool triangles = s.face_count() > 0 && s.triangular(0);
  const int M = triangles || resolution_v == 0 ? N : resolution_v;
  std::vector<int> index(static_cast<std::size_t>((N + 1) * (M + 1)));
  for (int f = 0; f < s.face_count(); ++f) {
    const Domain d = s.face(f).domain();
    const int base = static_cast<int>(t.parameter.size());
    std::fill(index.begin(), index.end(), -1);
    for (int j = 0; j <= M; ++j)
      for (int i = 0; i <= N; ++i) {
        if (triangles && i + j > N) continue;
        index[static_cast<std::size_t>(j * (N + 1) + i)] =
            static_cast<int>(t.parameter.size()) - base;
        t.parameter.emplace_back(i == N ? d.u1 : d.u0 + d.u_extent() * i / N,
                                 j == M ? d.v1 : d.v0 + d.v_extent() * j / M);
        t.face.push_back(f);
      }
    const auto at = [&](int i, int j) {
      return base + index[static_cast<std::size_t>(j * (N + 1) + i)];
    };
    for (int j = 0; j < M; ++j)
      for (int i = 0; i < N; ++i) {
        if (triangles && i + j >= N) continue;
        t.mesh.triangles.push_back({at(i, j), at(i + 1, j),
                                    triangles && i + j + 1 == N ? at(i, j + 1) : at(i + 1, j + 1)});
        if (!triangles || i + j + 1 < N)
          t.mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return t;
}
}  // namespace

TEST_CASE("tessellate_grid: the serial grid, bit for bit, at 1, 2 and 3 threads",
          "[tessellate][threads][issue20]") {
  // Quad faces (one torus face in several pieces of rows; a cube's six faces) and triangular
  // ones (Loop subdivision of an icosahedron: 20 faces).
  const SurfaceSet torus =
      make_surface_set(R"({"type":"torus","major_radius":2,"minor_radius":0.6})");
  const SurfaceSet cube =
      make_surface_set(R"({"type":"subdivision","mesh":")" + data("cube.obj") + "\"}");
  const SurfaceSet ico = make_surface_set(R"({"type":"subdivision","scheme":"loop","mesh":")" +
                                          data("icosahedron.obj") + "\"}");
  struct Case {
    const SurfaceSet* s;
    int n, nv;
  };
  for (const Case& c : {Case{&torus, 300, 0}, Case{&torus, 7, 130}, Case{&cube, 60, 0},
                        Case{&cube, 1, 3}, Case{&ico, 45, 0}, Case{&ico, 1, 0}}) {
    const Tessellation want = serial_grid(*c.s, c.n, c.nv);
    for (int threads : {1, 2, 3}) {
      TessellateOptions o;
      o.resolution = c.n, o.resolution_v = c.nv, o.threads = threads;
      const Tessellation got = tessellate_grid(*c.s, o);
      INFO(c.s->faces.size() << " faces at " << c.n << " x " << c.nv << ", " << threads
                             << " threads");
      REQUIRE(got.parameter.size() == want.parameter.size());
      REQUIRE(got.mesh.triangles.size() == want.mesh.triangles.size());
      CHECK(got.face == want.face);
      CHECK(got.mesh.triangles == want.mesh.triangles);
      CHECK(std::memcmp(got.parameter.data(), want.parameter.data(),
                        got.parameter.size() * sizeof(Vec2)) == 0);
    }
  }
}

TEST_CASE("A displaced torus's seams meet to the bit: one position and one normal per point",
          "[tessellate][issue20]") {
  // The grid's first and last columns (u = 0 and 1) and rows (v = 0 and 1) are separate vertices
  // (their uvs differ), evaluated separately. With angles in turns (simd::sincos_turns) they are
  // the same point with the same exact normal, bit for bit, so an engine that welds by position
  // and normal finds 32 × 32 points. (Before, the positions met but not the normals, whose
  // frames saw sin(2π · 1) = −2.4e−16: 33 × 33 distinct pairs.)
  TessellateOptions o;
  o.resolution = 32;
  o.bump = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":8,"fv":4})");
  o.displace = true;
  const Tessellation t =
      tessellate(make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})"), o);
  REQUIRE(t.mesh.positions.size() == 33 * 33);
  using Key = std::tuple<double, double, double>;
  std::set<Key> points;
  std::set<std::tuple<double, double, double, double, double, double>> with_normals;
  for (std::size_t k = 0; k < t.mesh.positions.size(); ++k) {
    const Vec3& p = t.mesh.positions[k];
    const Vec3& n = t.mesh.normals[k];
    points.insert({p.x(), p.y(), p.z()});
    with_normals.insert({p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
  }
  CHECK(points.size() == 32 * 32);
  CHECK(with_normals.size() == 32 * 32);
}
