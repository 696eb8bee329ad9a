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
