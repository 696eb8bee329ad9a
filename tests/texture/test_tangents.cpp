#include <map>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

TEST_CASE("MikkTSpace tangents are continuous across shared vertices of a UV sphere",
          "[tangents]") {
  TessellateOptions o;
  o.resolution = 32;
  const Tessellation t = tessellate(make_surface_set(R"({"type":"sphere","radius":1})"), o);
  const std::vector<Eigen::Vector4d> tan = mikktspace_tangents(t.mesh);
  std::map<int, Eigen::Vector4d> first;
  int shared = 0;
  for (std::size_t f = 0; f < t.mesh.triangles.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int vi = t.mesh.triangles[f][static_cast<std::size_t>(c)];
      const Eigen::Vector4d& x = tan[3 * f + static_cast<std::size_t>(c)];
      const auto [it, inserted] = first.emplace(vi, x);
      if (!inserted) {
        CHECK(it->second == x);  // every corner of a vertex: the same tangent, bit for bit
        ++shared;
      }
      const Vec3 T = x.head<3>(), n = t.mesh.normals[static_cast<std::size_t>(vi)];
      CHECK(std::abs(T.dot(n)) < 1e-12);
      CHECK(T.norm() == Approx(1).epsilon(1e-12));
      CHECK(x.w() == 1.0);  // the (u, v) parametrization has one orientation
    }
  CHECK(shared > 5000);
}

TEST_CASE("MikkTSpace tangents converge to the surface's p_u as the mesh is refined",
          "[tangents]") {
  // Triangle tangents are chords of the u lines: their angle to p_u is O(h), so doubling the
  // resolution must (about) halve the worst deviation away from the poles.
  std::vector<double> worst;
  for (int res : {32, 64}) {
    TessellateOptions o;
    o.resolution = res;
    const Tessellation t = tessellate(make_surface_set(R"({"type":"sphere","radius":1})"), o);
    const std::vector<Eigen::Vector4d> tan = mikktspace_tangents(t.mesh);
    double w = 0;
    for (std::size_t f = 0; f < t.mesh.triangles.size(); ++f)
      for (int c = 0; c < 3; ++c) {
        const Vec2 q =
            t.parameter[static_cast<std::size_t>(t.mesh.triangles[f][static_cast<std::size_t>(c)])];
        if (q.y() < 0.1 || q.y() > 0.9) continue;
        w = std::max(w, angle_between(Vec3(tan[3 * f + static_cast<std::size_t>(c)].head<3>()),
                                      Sphere(1).eval(q.x(), q.y()).p_u));
      }
    worst.push_back(w);
  }
  INFO("worst deviation " << worst[0] << " (32) and " << worst[1] << " (64)");
  CHECK(worst[1] < 0.6 * worst[0]);
  CHECK(worst[1] < 0.06);
}

TEST_CASE("A mirrored UV island flips the bitangent sign and is not welded", "[tangents]") {
  // Two quads side by side in the plane z = 0, sharing the seam x = 1. Left island uv = (x, y);
  // right island mirrored, uv = (2 − x, y): the seam vertices have equal UVs on both sides.
  TriangleMesh m;
  for (int y = 0; y <= 1; ++y)
    for (int x = 0; x <= 2; ++x) {
      m.positions.emplace_back(x, y, 0);
      m.normals.emplace_back(0, 0, 1);
      m.uvs.emplace_back(x <= 1 ? x : 2 - x, y);
    }
  // vertices: 0 1 2 (y = 0), 3 4 5 (y = 1); seam vertices 1 and 4.
  m.triangles = {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}};
  const std::vector<Eigen::Vector4d> t = mikktspace_tangents(m);
  for (int c = 0; c < 6; ++c) {
    CHECK(t[static_cast<std::size_t>(c)].w() == 1.0);                         // left island
    CHECK(t[static_cast<std::size_t>(c)].head<3>().isApprox(Vec3(1, 0, 0)));  // T along +u = +x
    CHECK(t[static_cast<std::size_t>(6 + c)].w() == -1.0);                    // mirrored island
    CHECK(
        t[static_cast<std::size_t>(6 + c)].head<3>().isApprox(Vec3(-1, 0, 0)));  // +u runs along −x
  }
  // Vertex 1 (seam) has corners on both islands: two frames, not one average.
  CHECK(t[1].head<3>().isApprox(Vec3(1, 0, 0)));
  CHECK(t[6].head<3>().isApprox(Vec3(-1, 0, 0)));
  // The bitangent w (n × T) is +v on both islands.
  for (const Eigen::Vector4d& x : t)
    CHECK((x.w() * Vec3(0, 0, 1).cross(Vec3(x.head<3>()))).isApprox(Vec3(0, 1, 0)));
}

TEST_CASE("Vertices equal in position, normal and UV are welded, whatever their indices",
          "[tangents][issue17]") {
  // The reference welds by value: a mesh given corner by corner (every triangle with its own
  // three vertices, as glTF's non-indexed primitives and many exporters give it) has the same
  // tangents as the indexed mesh, bit for bit (the same groups, summed in the same order).
  TessellateOptions o;
  o.resolution = 12;
  const Tessellation t = tessellate(make_surface_set(R"({"type":"sphere","radius":1})"), o);
  TriangleMesh loose;
  for (const auto& tri : t.mesh.triangles) {
    std::array<int, 3> corners{};
    for (int c = 0; c < 3; ++c) {
      const std::size_t v = static_cast<std::size_t>(tri[static_cast<std::size_t>(c)]);
      corners[static_cast<std::size_t>(c)] = static_cast<int>(loose.positions.size());
      loose.positions.push_back(t.mesh.positions[v]);
      loose.normals.push_back(t.mesh.normals[v]);
      loose.uvs.push_back(t.mesh.uvs[v]);
    }
    loose.triangles.push_back(corners);
  }
  const std::vector<Eigen::Vector4d> indexed = mikktspace_tangents(t.mesh);
  const std::vector<Eigen::Vector4d> unshared = mikktspace_tangents(loose);
  REQUIRE(indexed.size() == unshared.size());
  double worst = 0;
  for (std::size_t i = 0; i < indexed.size(); ++i) {
    worst = std::max(worst, angle_between(Vec3(indexed[i].head<3>()), Vec3(unshared[i].head<3>())));
    CHECK(indexed[i].w() == unshared[i].w());
  }
  CHECK(worst == 0.0);  // welded by index only: 2.88 rad (165°) off here

  // A hard edge: equal positions with different normals are not welded. Two faces of a cube
  // meeting at x = 1, z = 1, each with its own normal and the same UVs along the edge.
  TriangleMesh cube;
  const auto add = [&](const Vec3& p, const Vec3& n, const Vec2& w) {
    cube.positions.push_back(p), cube.normals.push_back(n), cube.uvs.push_back(w);
  };
  // top face z = 1 (normal +z), uv = (x, y); side face x = 1 (normal +x), uv = (2 − z, y)
  add({0, 0, 1}, {0, 0, 1}, {0, 0}), add({1, 0, 1}, {0, 0, 1}, {1, 0});
  add({1, 1, 1}, {0, 0, 1}, {1, 1}), add({0, 1, 1}, {0, 0, 1}, {0, 1});
  add({1, 0, 1}, {1, 0, 0}, {1, 0}), add({1, 0, 0}, {1, 0, 0}, {2, 0});
  add({1, 1, 0}, {1, 0, 0}, {2, 1}), add({1, 1, 1}, {1, 0, 0}, {1, 1});
  cube.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  const std::vector<Eigen::Vector4d> ct = mikktspace_tangents(cube);
  for (int c = 0; c < 6; ++c) {
    CHECK(ct[static_cast<std::size_t>(c)].head<3>().isApprox(Vec3(1, 0, 0)));       // top: +x
    CHECK(ct[static_cast<std::size_t>(6 + c)].head<3>().isApprox(Vec3(0, 0, -1)));  // side: −z
  }
}

TEST_CASE("Corners of one vertex that no edge connects keep their own tangents (a bow tie)",
          "[tangents][issue17]") {
  // Two fans in the plane z = 0 that share only vertex 0 at the origin. Fan A (x > 0) has
  // uv = (x, y): its tangent is +x. Fan B (x < 0) has uv = (y, −x), a rotation (orientation
  // kept): its tangent, ∂p/∂u, is +y. Vertex 0 has uv (0, 0) in both. The reference grows a
  // group across shared edges only, so A's corners at 0 get +x and B's get +y; merging every
  // corner of the vertex with one orientation gives (+x + +y)/√2, 45° off both.
  TriangleMesh m;
  const auto add = [&](double x, double y, bool fan_b) {
    m.positions.emplace_back(x, y, 0), m.normals.emplace_back(0, 0, 1);
    m.uvs.push_back(fan_b ? Vec2(y, -x) : Vec2(x, y));
  };
  add(0, 0, false);
  add(1, -1, false), add(1, 0, false), add(1, 1, false);  // 1 2 3: fan A
  add(-1, 1, true), add(-1, 0, true), add(-1, -1, true);  // 4 5 6: fan B
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 6}};
  const std::vector<Eigen::Vector4d> t = mikktspace_tangents(m);
  for (int c = 0; c < 6; ++c) {
    INFO("corner " << c);
    CHECK(t[static_cast<std::size_t>(c)].head<3>().isApprox(Vec3(1, 0, 0)));
    CHECK(t[static_cast<std::size_t>(6 + c)].head<3>().isApprox(Vec3(0, 1, 0)));
  }
  for (const Eigen::Vector4d& x : t) CHECK(x.w() == 1.0);
}

TEST_CASE("MikkTSpace refuses non-finite vertices and out-of-range indices, naming them",
          "[tangents][issue17]") {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.uvs = {{0, 0}, {1, 0}, {0, 1}};
  m.triangles = {{0, 1, 3}};
  CHECK_THROWS_MATCHES(
      mikktspace_tangents(m), IndexError,
      Catch::Matchers::Message("mikktspace_tangents: triangle 0 names vertex 3 of 3"));
  m.triangles = {{0, 1, 2}};
  m.uvs[2].y() = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_MATCHES(
      mikktspace_tangents(m), ArgumentError,
      Catch::Matchers::Message(
          "mikktspace_tangents: vertex 2 has a non-finite position, normal or UV"));
}

TEST_CASE("A triangle of zero UV area joins the group of the neighbor it shares an edge with",
          "[tangents][issue17]") {
  // A quad in z = 0 as two triangles. Triangle 0 (0, 1, 2) has uv = (x, y): tangent +x, w = +1.
  // Triangle 1 (0, 2, 3) has its UVs on one line (vertex 3's uv collapsed onto the diagonal):
  // zero UV area, no tangent of its own. The reference lets it join the group that reaches it
  // over the shared edge 0–2: its corners at 0 and 2 take +x and w = +1. It starts no group of
  // its own, so its corner at 3, which no group reaches, keeps the reference's default frame
  // T = (1, 0, 0), w = −1. (Blender 3.4's MikkTSpace, by hand: exactly these six frames.)
  // Treated as mirrored, it had w = −1 at all three corners and a tangent 90° off at 0 and 2.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.normals.assign(4, Vec3(0, 0, 1));
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0.5, 0.5}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<Eigen::Vector4d> t = mikktspace_tangents(m);
  for (std::size_t c = 0; c < 6; ++c) {
    INFO("corner " << c);
    CHECK(t[c].head<3>().isApprox(Vec3(1, 0, 0)));
    CHECK(t[c].w() == (c == 5 ? -1.0 : 1.0));
  }
}
