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
      // The (u, v) parametrization has one orientation: w = +1 at every corner but two. At
      // the pole v = 0 the grid's vertices (u, 0) coincide, so the triangles (i, 0), (i + 1, 0),
      // (i + 1, 1) are degenerate (two corners at one position) and take part in nothing; the
      // vertex (1, 0) is in no other triangle, so its one corner keeps the reference's default
      // frame (1, 0, 0), w = −1 (as Blender 3.4's MikkTSpace gives it). The welded mesh gives
      // the pole v = 1 one position too (the sphere's own evaluations there differ by 1e-16), so
      // the same holds there for (0, 1), only in the degenerate (i, M−1), (i+1, M), (i, M).
      const Vec2 q = t.parameter[static_cast<std::size_t>(vi)];
      if (q == Vec2(1, 0) || q == Vec2(0, 1))
        CHECK(x == Eigen::Vector4d(1, 0, 0, -1));
      else
        CHECK(x.w() == 1.0);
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

namespace {

// A planar mesh (normal +z everywhere) from positions, UVs and triangles.
TriangleMesh planar(std::vector<Vec3> p, std::vector<Vec2> uv, std::vector<std::array<int, 3>> t) {
  TriangleMesh m;
  m.normals.assign(p.size(), Vec3(0, 0, 1));
  m.positions = std::move(p), m.uvs = std::move(uv), m.triangles = std::move(t);
  return m;
}

}  // namespace

// The expectations below are derived by hand; every mesh was also checked by hand against
// Blender 3.4's MikkTSpace (fed the same corners): all agree within 1e-5° with every sign equal.

TEST_CASE("A degenerate triangle bridges no groups and copies the first good corner's frame",
          "[tangents][issue17]") {
  // V = 0 is shared by A0 = (0, 1, 2), uv = (x, y) (tangent +x) and A1 = (0, 3, 4), uv = (y, −x)
  // (tangent +y); between them B = (0, 2, 3) has two corners at one position (2 and 3, which
  // differ in UV): degenerate, like the triangles at a UV sphere's pole. The reference takes
  // it out of the edge graph, so A0 and A1 are not grouped through it (joined, their corners
  // at V would get (+x + +y)/√2), and B's corners copy the first good corner of their vertex.
  const TriangleMesh m =
      planar({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, 0}, {0, 1, 0}},
             {{0, 0}, {1, 0}, {1, 1}, {1, -1}, {1, 0}}, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}});
  const Eigen::Vector4d x(1, 0, 0, 1), y(0, 1, 0, 1);
  const std::vector<Eigen::Vector4d> t = mikktspace_tangents(m);
  const std::vector<Eigen::Vector4d> expected = {x, x, x, x, x, y, y, y, y};
  for (std::size_t i = 0; i < 9; ++i) CHECK(t[i].isApprox(expected[i]));
  // In the other order, V's first good corner is A1's: B's corner at V copies +y.
  TriangleMesh r = m;
  r.triangles = {{0, 3, 4}, {0, 2, 3}, {0, 1, 2}};
  const std::vector<Eigen::Vector4d> u = mikktspace_tangents(r);
  const std::vector<Eigen::Vector4d> reversed = {y, y, y, y, x, y, x, x, x};
  for (std::size_t i = 0; i < 9; ++i) CHECK(u[i].isApprox(reversed[i]));
}

TEST_CASE("The two triangles of a quad share its corners and take one orientation",
          "[tangents][issue17]") {
  // Quad 0 1 2 3 (the unit square) with vertex 2's UV folded over to (−0.2, 0.3). quad_split_02:
  // the UV diagonal 0–2 (0.13) is shorter than 1–3 (2), so (0, 1, 2) and (0, 2, 3). Their UV
  // areas (doubled) are +0.3 and −0.2: they disagree, and the quad takes the larger one's, +1.
  // Each keeps its own σ ∂p/∂u (σ its own orientation, as the reference stores it before the
  // quad decides): (1, 0, 0) for the first, −(1, 0.7, 0) for the second. Corners 0 and 2 are
  // in both, with angle π/4 in each: T ∝ (1, 0) + (−1, −0.7)/|(1, 0.7)|.
  const std::array<Vec3, 4> p{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  const std::array<Vec2, 4> uv{Vec2(0, 0), Vec2(1, 0), Vec2(-0.2, 0.3), Vec2(0, 1)};
  REQUIRE(quad_split_02(p, uv));
  TriangleMesh m = planar({p.begin(), p.end()}, {uv.begin(), uv.end()}, {{0, 1, 2}, {0, 2, 3}});
  m.faces = {7, 7};
  const std::vector<Eigen::Vector4d> t = mikktspace_tangents(m);
  const Vec3 second = -Vec3(1, 0.7, 0).normalized();
  const Vec3 diagonal = (Vec3(1, 0, 0) + second).normalized();
  const std::vector<Vec3> expected = {diagonal, {1, 0, 0}, diagonal, diagonal, diagonal, second};
  for (std::size_t i = 0; i < 6; ++i) {
    INFO("corner " << i);
    CHECK(Vec3(t[i].head<3>()).isApprox(expected[i]));
    CHECK(t[i].w() == 1.0);
  }
  CHECK(t[0] == t[3]);  // one slot per quad corner
  CHECK(t[2] == t[4]);
  // As two separate faces the second is mirrored: w = −1 on its corners, and no shared frame.
  m.faces.clear();
  const std::vector<Eigen::Vector4d> separate = mikktspace_tangents(m);
  for (std::size_t i = 3; i < 6; ++i) CHECK(separate[i].w() == -1.0);
  CHECK(Vec3(separate[1].head<3>()).isApprox(Vec3(1, 0, 0)));
  CHECK(!Vec3(separate[0].head<3>()).isApprox(diagonal));
  // Face numbers must be none or one per triangle.
  m.faces = {1};
  CHECK_THROWS_AS(mikktspace_tangents(m), ArgumentError);
}

TEST_CASE("A quad with one degenerate triangle gives its lone corner the good one's frame",
          "[tangents][issue17]") {
  // Quad 0 1 2 3 with corners 2 and 3 at one position (1, 1) but different UVs. UV diagonals:
  // 0–2 has 2, 1–3 has 1.25, so the split is (0, 1, 3), (1, 2, 3); the second is degenerate.
  // The good one: d1 = (1, 0), d2 = (1, 1), t1 = (0, −1), t2 = (1, −0.5), so
  // ∂p/∂u ∝ d1 t2.v − d2 t1.v = (0.5, 1), orientation +. Corner 2, which the good triangle
  // lacks, copies its corner at the same position (3). As two separate triangles, vertex 2 is
  // in the degenerate one only and keeps the default frame (1, 0, 0), w = −1.
  const std::array<Vec3, 4> p{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(1, 1, 0)};
  const std::array<Vec2, 4> uv{Vec2(0, 0), Vec2(0, -1), Vec2(1, -1), Vec2(1, -0.5)};
  REQUIRE(!quad_split_02(p, uv));
  TriangleMesh m = planar({p.begin(), p.end()}, {uv.begin(), uv.end()}, {{0, 1, 3}, {1, 2, 3}});
  m.faces = {0, 0};
  const Vec3 good = Vec3(0.5, 1, 0).normalized();
  const std::vector<Eigen::Vector4d> t = mikktspace_tangents(m);
  for (std::size_t i = 0; i < 6; ++i) {
    INFO("corner " << i);
    CHECK(Vec3(t[i].head<3>()).isApprox(good));
    CHECK(t[i].w() == 1.0);
  }
  m.faces.clear();
  const std::vector<Eigen::Vector4d> separate = mikktspace_tangents(m);
  CHECK(separate[4] == Eigen::Vector4d(1, 0, 0, -1));
  CHECK(Vec3(separate[3].head<3>()).isApprox(good));
}

TEST_CASE("MikkTSpace splits a quad along its shorter UV diagonal, then its shorter one in space",
          "[tangents][issue17]") {
  const std::array<Vec3, 4> square{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  const std::array<Vec2, 4> unit{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  CHECK(quad_split_02(square, unit));  // both ties: 0–2
  CHECK(!quad_split_02(square, {Vec2(0, 0), Vec2(1, 0), Vec2(1.1, 1), Vec2(0, 1)}));  // UV 1–3
  CHECK(quad_split_02(square, {Vec2(0, 0), Vec2(1, 0), Vec2(0.9, 1), Vec2(0, 1)}));   // UV 0–2
  const std::array<Vec3, 4> kite{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1.2, 1.2, 0), Vec3(0, 1, 0)};
  CHECK(!quad_split_02(kite, unit));  // UV tie, space 1–3 shorter
}

TEST_CASE("Four mirrored islands meeting at a point keep four frames there",
          "[tangents][issue17]") {
  // The square [−1, 1]² in 4 × 4 cells with uv = (|x|, |y|): four islands, each an (anti-)
  // reflection of the first. Tangent ∂p/∂u = sign(x) x̂; orientation sign(x) sign(y). At the
  // center all corners weld (uv (0, 0)); the two islands of orientation +1 touch only there,
  // so they keep ±x̂ (merged they would cancel), and the axis vertices join no islands of
  // the other orientation.
  TriangleMesh m;
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) {
      const double x = i / 2.0 - 1, y = j / 2.0 - 1;
      m.positions.emplace_back(x, y, 0), m.normals.emplace_back(0, 0, 1);
      m.uvs.emplace_back(std::abs(x), std::abs(y));
    }
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const int a = 5 * j + i;
      m.triangles.push_back({a, a + 1, a + 6}), m.triangles.push_back({a, a + 6, a + 5});
    }
  const std::vector<Eigen::Vector4d> t = mikktspace_tangents(m);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    Vec3 center = Vec3::Zero();
    for (const int v : m.triangles[f]) center += m.positions[static_cast<std::size_t>(v)] / 3;
    const double sx = center.x() > 0 ? 1 : -1, sy = center.y() > 0 ? 1 : -1;
    for (std::size_t c = 0; c < 3; ++c) {
      INFO("triangle " << f << " corner " << c);
      CHECK(t[3 * f + c] == Eigen::Vector4d(sx, 0, 0, sx * sy));
    }
  }
}

TEST_CASE("Sheared UVs give the exact ∂p/∂u, and an edge shared three times pairs first come",
          "[tangents][issue17]") {
  // An affine UV map uv = A (x, y) of a planar grid: every triangle's ∂p/∂u is the first column
  // of A⁻¹, so every corner's tangent is that column, normalized.
  Eigen::Matrix2d A;
  A << 0.5, 0.3, -0.1, 0.7;
  TriangleMesh m;
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 3; ++i) {
      m.positions.emplace_back(i, j, 0), m.normals.emplace_back(0, 0, 1);
      m.uvs.push_back(A * Vec2(i, j));
    }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const int a = 4 * j + i;
      m.triangles.push_back({a, a + 1, a + 5}), m.triangles.push_back({a, a + 5, a + 4});
    }
  const Vec2 column = A.inverse().col(0).normalized();
  for (const Eigen::Vector4d& x : mikktspace_tangents(m))
    CHECK(x.isApprox(Eigen::Vector4d(column.x(), column.y(), 0, 1)));

  // A butterfly: triangles 0, 1 and 2 all use the edge 0–1 (0 one way, 1 and 2 the other). The
  // reference pairs an edge with the first free one that runs the other way: 0 with 1, and 2
  // stays alone. So the result is that of {0, 1} and {2} computed apart.
  TriangleMesh b = planar({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, -0.5, 0.8}},
                          {{0, 0}, {1, 0.5}, {0.5, 1}, {0.5, -1}, {0.3, -0.6}},
                          {{0, 1, 2}, {1, 0, 3}, {1, 0, 4}});
  const std::vector<Eigen::Vector4d> all = mikktspace_tangents(b);
  TriangleMesh pair = b, alone = b;
  pair.triangles.pop_back();
  alone.triangles = {b.triangles[2]};
  std::vector<Eigen::Vector4d> apart = mikktspace_tangents(pair);
  for (const Eigen::Vector4d& x : mikktspace_tangents(alone)) apart.push_back(x);
  for (std::size_t i = 0; i < 9; ++i) CHECK(all[i] == apart[i]);
  CHECK(all[1] == all[3]);                                          // vertex 1 in 0 and 1
  CHECK(!Vec3(all[6].head<3>()).isApprox(Vec3(all[3].head<3>())));  // and in 2: two frames
}
