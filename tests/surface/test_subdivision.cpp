#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <catch2/catch.hpp>
#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_common.hpp"

using namespace wrinkle;

namespace {

std::string data(const std::string& f) { return std::string(WRINKLE_TEST_DATA) + "/" + f; }

SubdivisionPtr load(const std::string& file,
                    SubdivisionScheme scheme = SubdivisionScheme::catmull_clark,
                    int level = SubdivisionOptions{}.level) {
  SubdivisionOptions o;
  o.scheme = scheme;
  o.level = level;
  return make_subdivision_surface(read_control_mesh(data(file)), o, file);
}

// Uniform cubic B-spline basis and derivatives (the closed form of a regular patch).
struct BSpline {
  double b[4], db[4], ddb[4];
  explicit BSpline(double t) {
    const double s = 1 - t;
    b[0] = s * s * s / 6, b[1] = (3 * t * t * t - 6 * t * t + 4) / 6;
    b[2] = (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6, b[3] = t * t * t / 6;
    db[0] = -s * s / 2, db[1] = (3 * t * t - 4 * t) / 2, db[2] = (-3 * t * t + 2 * t + 1) / 2,
    db[3] = t * t / 2;
    ddb[0] = s, ddb[1] = 3 * t - 2, ddb[2] = -3 * t + 1, ddb[3] = t;
  }
};

// Worst relative error of analytic derivatives against central differences of p (first)
// and of the analytic first derivatives (second) on one face.
struct FdError {
  double first = 0, second = 0;
};
FdError fd_error(const SubdivisionSurface& s, int face, double u, double v, double h = 1e-5) {
  const SurfaceSample c = s.eval(face, u, v);
  const SurfaceSample up = s.eval(face, u + h, v), um = s.eval(face, u - h, v);
  const SurfaceSample vp = s.eval(face, u, v + h), vm = s.eval(face, u, v - h);
  const double s1 = c.p_u.norm() + c.p_v.norm(),
               s2 = c.p_uu.norm() + c.p_uv.norm() + c.p_vv.norm() + s1;
  FdError e;
  e.first =
      std::max(((up.p - um.p) / (2 * h) - c.p_u).norm(), ((vp.p - vm.p) / (2 * h) - c.p_v).norm()) /
      s1;
  e.second = std::max({((up.p_u - um.p_u) / (2 * h) - c.p_uu).norm(),
                       ((vp.p_u - vm.p_u) / (2 * h) - c.p_uv).norm(),
                       ((vp.p_v - vm.p_v) / (2 * h) - c.p_vv).norm()}) /
             s2;
  return e;
}

}  // namespace

TEST_CASE("A regular quad face is the bicubic B-spline patch of its 4x4 control points",
          "[subdivision]") {
  const ControlMesh mesh = read_control_mesh(data("grid.obj"));
  const SubdivisionPtr s = make_subdivision_surface(mesh, {}, "grid");
  const int face = 2 * 5 + 2;  // the center face of the 5 × 5 grid; its 1-ring is regular
  for (const Vec2& q : test::random_points(40, 41, 0.0, 1.0)) {
    const BSpline bu(q.x()), bv(q.y());
    SurfaceSample ref;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const Vec3& P = mesh.positions[static_cast<std::size_t>((1 + j) * 6 + (1 + i))];
        ref.p += bu.b[i] * bv.b[j] * P, ref.p_u += bu.db[i] * bv.b[j] * P,
            ref.p_v += bu.b[i] * bv.db[j] * P;
        ref.p_uu += bu.ddb[i] * bv.b[j] * P, ref.p_uv += bu.db[i] * bv.db[j] * P,
            ref.p_vv += bu.b[i] * bv.ddb[j] * P;
      }
    const SurfaceSample x = s->eval(face, q.x(), q.y());
    CHECK((x.p - ref.p).norm() < 1e-12);
    CHECK((x.p_u - ref.p_u).norm() < 1e-12);
    CHECK((x.p_v - ref.p_v).norm() < 1e-12);
    CHECK((x.p_uu - ref.p_uu).norm() < 1e-12);
    CHECK((x.p_uv - ref.p_uv).norm() < 1e-12);
    CHECK((x.p_vv - ref.p_vv).norm() < 1e-12);
  }
}

TEST_CASE("Derivatives on regular patches match central differences", "[subdivision]") {
  const SubdivisionPtr s = load("grid.obj");
  for (int face = 0; face < s->face_count(); ++face)
    for (const Vec2& q : test::random_points(6, 42 + static_cast<unsigned>(face), 0.05, 0.95)) {
      const FdError e = fd_error(*s, face, q.x(), q.y());
      INFO("face " << face << " at (" << q.x() << ", " << q.y() << ")");
      CHECK(e.first <= 1e-7);
      CHECK(e.second <= 1e-7);
    }
}

TEST_CASE("n-gon sub-face derivatives are corrected (Far returns 2x and 4x)",
          "[subdivision][quirk]") {
  const SubdivisionPtr s = load("prism.obj");
  CHECK(s->face_count() == 5 + 5 + 5);   // two pentagons of five sub-faces each, five quads
  for (int face = 0; face < 10; ++face)  // the sub-faces of the two pentagons
    for (const Vec2& q : test::random_points(5, 43, 0.3, 0.7)) {
      const FdError e = fd_error(*s, face, q.x(), q.y());
      INFO("sub-face " << face);
      CHECK(e.first <= 1e-6);
      CHECK(e.second <= 1e-5);
    }
}

TEST_CASE("Loop second derivatives are corrected on rotated triangles", "[subdivision][quirk]") {
  const SubdivisionPtr s = load("icosahedron.obj", SubdivisionScheme::loop);
  int checked = 0;
  for (int face = 0; face < s->face_count(); ++face)
    for (const Vec2& q :
         test::random_points(8, 44, 0.2, 0.4)) {  // u + v ≤ 0.8 < 1: inside the triangle
      const FdError e = fd_error(*s, face, q.x(), q.y());
      INFO("face " << face << " at (" << q.x() << ", " << q.y() << ")");
      CHECK(e.first <= 1e-6);
      CHECK(e.second <= 1e-4);
      ++checked;
    }
  CHECK(checked == 160);
}

TEST_CASE("Cube vertices land on the Catmull-Clark limit points", "[subdivision]") {
  const ControlMesh mesh = read_control_mesh(data("cube.obj"));
  const SubdivisionPtr s = make_subdivision_surface(mesh, {}, "cube");
  // v∞ = (n² v + 4 Σ e_j + Σ f_j) / (n (n + 5)), n = 3: edge neighbors e_j, face-diagonal f_j.
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int v = mesh.face_vertices[static_cast<std::size_t>(4 * f)];
    const Vec3 P = mesh.positions[static_cast<std::size_t>(v)];
    Vec3 e = Vec3::Zero(), d = Vec3::Zero();
    for (const Vec3& Q : mesh.positions) {
      const int differ = (Q - P)
                             .cwiseAbs()
                             .unaryExpr([](double x) { return x > 1 ? 1.0 : 0.0; })
                             .cast<int>()
                             .sum();
      if (differ == 1) e += Q;
      if (differ == 2) d += Q;
    }
    const Vec3 limit = (9 * P + 4 * e + d) / 24;
    CHECK((s->eval(f, 0, 0).p - limit).norm() < 1e-12);
  }
}

TEST_CASE("Octahedron vertices land on the Loop limit points", "[subdivision]") {
  const ControlMesh mesh = read_control_mesh(data("octahedron.obj"));
  const SubdivisionPtr s = make_subdivision_surface(
      mesh, {SubdivisionScheme::loop, SubdivisionOptions{}.level, {}}, "octahedron");
  // v∞ = (1 − n ω) v + ω Σ v_j, ω = 1 / (n + 3/(8β)), β = (5/8 − (3/8 + cos(2π/n)/4)²) / n.
  const int n = 4;
  const double c = 3.0 / 8 + std::cos(kTwoPi / n) / 4, beta = (5.0 / 8 - c * c) / n;
  const double omega = 1 / (n + 3 / (8 * beta));
  for (int f = 0; f < mesh.face_count(); ++f) {
    const int v = mesh.face_vertices[static_cast<std::size_t>(3 * f)];
    const Vec3 P = mesh.positions[static_cast<std::size_t>(v)];
    Vec3 ring = Vec3::Zero();
    for (const Vec3& Q : mesh.positions)
      if ((Q - P).norm() > 0.1 && (Q + P).norm() > 0.1) ring += Q;  // the four neighbors
    const Vec3 limit = (1 - n * omega) * P + omega * ring;
    CHECK((s->eval(f, 0, 0).p - limit).norm() < 1e-12);
  }
}

TEST_CASE("Near an extraordinary vertex the derivative error shrinks with the isolation level",
          "[subdivision]") {
  // 160 points log-spaced from 1e-3 to 0.3 from a valence-3 corner of the cube. A point
  // closer than about 2^-level lies in a Gregory end cap, whose derivatives only approximate
  // the limit's; raising the level moves the cap's region towards the corner, so the mean
  // error must fall at every step (measured: 4.2e-3 at level 2 to 1.8e-3 at level 8).
  const ControlMesh cube = read_control_mesh(data("cube.obj"));
  std::vector<double> mean;
  for (int level = 2; level <= 8; ++level) {
    SubdivisionOptions o;
    o.level = level;
    const SubdivisionPtr s = make_subdivision_surface(cube, o, "cube");
    double sum = 0;
    int n = 0;
    for (int k = 0; k < 40; ++k)
      for (int j = 0; j < 4; ++j) {
        const double t = 1e-3 * std::pow(300.0, k / 39.0);
        const double u = t * (1 + 0.3 * j) / 1.9, v = t * (1.9 - 0.3 * j) / 1.9, h = 1e-7;
        const SurfaceSample c = s->eval(0, u, v);
        sum += ((s->eval(0, u + h, v).p - s->eval(0, u - h, v).p) / (2 * h) - c.p_u).norm() /
               c.p_u.norm();
        ++n;
      }
    mean.push_back(sum / n);
    INFO("level " << level << ": mean relative p_u error " << mean.back());
    if (mean.size() > 1) CHECK(mean.back() < mean[mean.size() - 2]);
  }
  CHECK(mean.back() < 0.5 * mean.front());
}

TEST_CASE("Exact displaced normals on subdivision faces match the oracle, slope 2",
          "[subdivision][normals]") {
  const SubdivisionPtr s = load("grid.obj");
  const auto bump = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":1,"fv":1})");
  const SurfacePtr face = s->face(12);
  for (const Vec2& q : test::random_points(30, 45, 0.05, 0.95)) {
    const Vec3 e = displaced_normal(*face, *bump, q.x(), q.y(), NormalMethod::exact);
    CHECK(angle_between(e, finite_difference_normal(*face, *bump, q.x(), q.y())) <= 1e-7);
  }
  const AccuracyReport r = accuracy_study(*face, bump, 16);
  CHECK(r.slope == Approx(2).margin(0.1));
  CHECK(r.bound_violations == 0);
}

TEST_CASE("Face-varying UVs and their derivatives", "[subdivision][uv]") {
  const SubdivisionPtr s = load("grid.obj");
  REQUIRE(s->has_uvs());
  const double h = 1e-6;
  for (const Vec2& q : test::random_points(20, 46, 0.05, 0.95)) {
    const UVSample t = s->uv(12, q.x(), q.y());
    CHECK(((s->uv(12, q.x() + h, q.y()).st - s->uv(12, q.x() - h, q.y()).st) / (2 * h) - t.st_u)
              .norm() < 1e-8);
    CHECK(((s->uv(12, q.x(), q.y() + h).st - s->uv(12, q.x(), q.y() - h).st) / (2 * h) - t.st_v)
              .norm() < 1e-8);
    // The grid's UVs are (x, y) / 5 of a uniform grid: the limit UVs are linear there.
    CHECK(t.st.x() == Approx((2 + q.x()) / 5).margin(1e-12));
    CHECK(t.st.y() == Approx((2 + q.y()) / 5).margin(1e-12));
  }
}

TEST_CASE("Subdivision options and faces are validated", "[subdivision]") {
  CHECK_THROWS_WITH(load("cube.obj", SubdivisionScheme::loop),
                    Catch::Contains("Loop scheme takes triangles only"));
  CHECK_THROWS_AS(load("cube.obj", SubdivisionScheme::catmull_clark, 0), SpecError);
  const SubdivisionPtr s = load("cube.obj");
  CHECK(s->face_count() == 6);
  CHECK_THROWS_AS(s->eval(6, 0.5, 0.5), wrinkle::IndexError);
  CHECK_THROWS_AS(s->eval(-1, 0.5, 0.5), wrinkle::IndexError);
}

TEST_CASE("Boundary corners: smooth with edge-only, interpolated with edge-and-corner",
          "[subdivision][quirk]") {
  // Pins generateLegacySharpCornerPatches = false: the legacy default makes the smooth
  // valence-2 corner sharp even under edge-only interpolation.
  const ControlMesh mesh = read_control_mesh(data("grid.obj"));
  const Vec3 corner = mesh.positions[0], along_u = mesh.positions[1], along_v = mesh.positions[6];
  SubdivisionOptions o;
  const SubdivisionPtr smooth = make_subdivision_surface(mesh, o, "grid");
  CHECK((smooth->eval(0, 0, 0).p - (along_u + 4 * corner + along_v) / 6).norm() < 1e-12);
  o.boundary = BoundaryInterpolation::edge_and_corner;
  const SubdivisionPtr sharp = make_subdivision_surface(mesh, o, "grid");
  CHECK((sharp->eval(0, 0, 0).p - corner).norm() < 1e-12);
  // Boundary faces have patches at all (the default interpolation would give them none).
  CHECK_NOTHROW(smooth->eval(4, 0.5, 0.5));
}

TEST_CASE("Creases pull the limit surface towards the control edges", "[subdivision]") {
  const ControlMesh creased = read_control_mesh(data("creased.obj"));
  ControlMesh plain = creased;
  plain.creases.clear();
  plain.corners.clear();
  const SubdivisionPtr c = make_subdivision_surface(creased, {}, "creased");
  const SubdivisionPtr p = make_subdivision_surface(plain, {}, "plain");
  // Face 1 is the top (vertices 4 5 6 7); (0.5, 0) is the middle of edge 4–5 (sharpness 2),
  // (0.5, 1) of edge 6–7 (infinitely sharp): the control edge midpoint is (0, ±1, 1).
  const auto distance = [](const SubdivisionPtr& s, double u, double v, const Vec3& target) {
    return (s->eval(1, u, v).p - target).norm();
  };
  CHECK(distance(c, 0.5, 0, Vec3(0, -1, 1)) < 0.5 * distance(p, 0.5, 0, Vec3(0, -1, 1)));
  CHECK(distance(c, 0.5, 1, Vec3(0, 1, 1)) < 0.5 * distance(p, 0.5, 1, Vec3(0, 1, 1)));
  // The semi-sharp corner (vertex 0, sharpness 3) is pulled towards its control point too:
  // face 0 starts there.
  CHECK((c->eval(0, 0, 0).p - creased.positions[0]).norm() <
        0.5 * (p->eval(0, 0, 0).p - creased.positions[0]).norm());
  // Batch evaluation agrees with single evaluation.
  const std::vector<int> f = {0, 1, 5};
  const std::vector<double> u = {0.1, 0.5, 0.9}, v = {0.2, 0.5, 0.3};
  std::vector<SurfaceSample> out(3);
  c->eval_batch(f, u, v, out);
  for (std::size_t i = 0; i < 3; ++i) CHECK(out[i].p == c->eval(f[i], u[i], v[i]).p);
}

TEST_CASE("Parameters outside a face's domain are refused, not extrapolated", "[subdivision]") {
  // Found by fuzzing `wrinkle eval`: (u, v) = (3e27, 0) gave a point 1e86 away and a zero normal.
  const SubdivisionPtr cc = load("cube.obj", SubdivisionScheme::catmull_clark);
  CHECK_NOTHROW(cc->eval(0, 0.0, 1.0));
  CHECK_NOTHROW(cc->eval(0, 1.0 + 1e-12, -1e-12));  // rounding at the edge is fine
  CHECK_THROWS_WITH(cc->eval(0, 1.5, 0.5), Catch::Contains("outside face 0's domain"));
  CHECK_THROWS_WITH(cc->eval(2, 3e27, 0), Catch::Contains("outside face 2's domain"));
  CHECK_THROWS(cc->eval(0, NAN, 0.5));
  const SubdivisionPtr loop = load("octahedron.obj", SubdivisionScheme::loop);
  CHECK_NOTHROW(loop->eval(0, 0.5, 0.5));
  CHECK_THROWS_WITH(loop->eval(0, 0.7, 0.7), Catch::Contains("u + v <= 1"));
}

TEST_CASE("Subnormal coordinates at an extraordinary corner evaluate as the corner",
          "[subdivision]") {
  // Found by the robustness test: OpenSubdiv's bases gave NaN for (1, 5e-324) on the cube.
  const SubdivisionPtr cc = load("cube.obj", SubdivisionScheme::catmull_clark);
  const double tiny = std::numeric_limits<double>::denorm_min();
  for (int f = 0; f < cc->face_count(); ++f) {
    for (double t : {tiny, 1e-315, -1e-320}) {
      const SurfaceSample a = cc->eval(f, 1, t), b = cc->eval(f, 1, 0);
      REQUIRE(a.p.allFinite());
      CHECK(a.p == b.p);
      CHECK(a.p_u == b.p_u);
      const SurfaceSample c = cc->eval(f, t, t), d = cc->eval(f, 0, 0);
      CHECK(c.p == d.p);
    }
  }
}

namespace {
// An n × n grid of quads, split into triangles or not, with a semi-sharp crease on each cell's
// bottom edge or not: the kinds of meshes whose refinement the memory estimate was fitted on.
// A "Vm…:" figure of /proc/self/status, in KiB.
[[maybe_unused]] double status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::strlen(key)));
  return -1;
}

ControlMesh refinement_grid(int n, bool triangles, bool creases) {
  ControlMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(i, j, 0.1 * ((i * 7 + j * 3) % 5));
  const auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (triangles) {
        m.face_sizes.insert(m.face_sizes.end(), {3, 3});
        m.face_vertices.insert(m.face_vertices.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1),
                                                       id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.face_sizes.push_back(4);
        m.face_vertices.insert(m.face_vertices.end(),
                               {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
      if (creases) m.creases.push_back({id(i, j), id(i + 1, j), 9.5});
    }
  return m;
}

// One n-gon (n > 0), or a vertex in -n quads (a wheel): both isolate a vertex of valence |n|.
// Unused under AddressSanitizer, where peak memory is not measured.
[[maybe_unused]] ControlMesh high_valence(int n) {
  ControlMesh m;
  const int v = std::abs(n);
  const auto ring = [&](double r, double shift) {
    for (int i = 0; i < v; ++i) {
      const double a = 2 * M_PI * (i + shift) / v;
      m.positions.emplace_back(r * std::cos(a), r * std::sin(a), 0);
    }
  };
  if (n > 0) {
    ring(1, 0);
    m.face_sizes.push_back(n);
    for (int i = 0; i < n; ++i) m.face_vertices.push_back(i);
  } else {
    m.positions.emplace_back(0, 0, 0.3);
    ring(1, 0), ring(2, 0.5);
    for (int i = 0; i < v; ++i) {
      m.face_sizes.push_back(4);
      m.face_vertices.insert(m.face_vertices.end(), {0, 1 + i, 1 + v + i, 1 + (i + 1) % v});
    }
  }
  return m;
}
}  // namespace

TEST_CASE("The refinement memory estimate bounds the peak and refuses over the budget",
          "[subdivision][limits]") {
#if WRINKLE_TEST_ASAN
  WARN(
      "peak memory not measured: under AddressSanitizer it includes the shadow and the quarantine");
#else
  struct Case {
    int n;  // grid cells per side; 0: high_valence(valence)
    bool triangles, creases;
    int level, valence = 0;
  };
  // The peak of the high-valence cases grows as the valence squared (a 1024-gon: 340 MB).
  for (const Case c : {Case{8, true, false, 10}, Case{8, false, true, 7}, Case{4, true, true, 10},
                       Case{16, false, false, 10}, Case{8, true, false, 1},
                       Case{0, false, false, 1, 384}, Case{0, false, false, 10, -384}}) {
    const ControlMesh m =
        c.n ? refinement_grid(c.n, c.triangles, c.creases) : high_valence(c.valence);
    SubdivisionOptions o;
    o.level = c.level;
    const double estimate = static_cast<double>(subdivision_memory_estimate(m, o));
    // The peak in a child process: this process's earlier tests would hide it.
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      // Free memory back to the system and reset the high-water mark (Linux ≥ 4.0), so that
      // the peak counts what the construction itself makes resident.
      ::malloc_trim(0);
      if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w"))
        std::fputs("5", f), std::fclose(f);
      const double before = status_kib("VmRSS:");
      const SubdivisionPtr s = make_subdivision_surface(m, o);
      const double grown = 1024.0 * (status_kib("VmHWM:") - before);
      (void)!::write(fds[1], &grown, sizeof grown);
      ::_exit(s->face_count() > 0 ? 0 : 1);
    }
    double peak = -1;
    REQUIRE(::read(fds[0], &peak, sizeof peak) == sizeof peak);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ::close(fds[0]), ::close(fds[1]);
    INFO("n " << c.n << (c.triangles ? " triangles" : " quads") << (c.creases ? " creased" : "")
              << " valence " << c.valence << " level " << c.level << ": peak " << peak / 1e6
              << " MB, estimate " << estimate / 1e6 << " MB");
    CHECK(WIFEXITED(status));
    CHECK(peak <= estimate);
    CHECK(estimate <= 12 * peak + 12e6);  // an estimate, not a refusal of everything
  }
#endif
  // Refused before OpenSubdiv runs: 2048 triangles at level 10 need ~0.6 GB.
  const ControlMesh big = refinement_grid(32, true, false);
  SubdivisionOptions o;
  set_memory_budget(std::size_t{128} << 20);
  CHECK_THROWS_WITH(make_subdivision_surface(big, o, "grid.obj"),
                    Catch::Contains("grid.obj: the level-10 limit surface of 2048 faces needs") &&
                        Catch::Contains("over the memory budget"));
  o.level = 1;
  CHECK_NOTHROW(make_subdivision_surface(big, o, "grid.obj"));
  set_memory_budget(0);
}

TEST_CASE("A directly constructed SubdivisionSurface has working faces", "[subdivision][issue15]") {
  // Issue 15.10: the public constructor made an object whose face() threw bad_weak_ptr
  // (face() called shared_from_this). Faces now share the surface's data instead.
  SurfacePtr face;
  SurfaceSample direct;
  {
    const SubdivisionSurface s(read_control_mesh(std::string(WRINKLE_TEST_DATA) + "/cube.obj"), {});
    REQUIRE_NOTHROW(face = s.face(2));
    direct = s.eval(2, 0.3, 0.6);
  }  // the surface is gone; its face still evaluates, to the same values
  const SurfaceSample via_face = face->eval(0.3, 0.6);
  CHECK(via_face.p == direct.p);
  CHECK(via_face.p_uv == direct.p_uv);
  const auto shared =
      make_subdivision_surface(read_control_mesh(std::string(WRINKLE_TEST_DATA) + "/cube.obj"), {});
  CHECK(shared->face(2)->eval(0.3, 0.6).p == direct.p);
}

TEST_CASE("Batch evaluation is the same on 1, 2 and 3 threads and names the first bad point",
          "[subdivision][batch][issue20]") {
  const SubdivisionPtr cc = load("cube.obj", SubdivisionScheme::catmull_clark);
  const std::size_t n = 20'000;  // five pieces of 4096
  std::vector<int> f(n);
  std::vector<double> u(n), v(n);
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> U(0, 1);
  for (std::size_t i = 0; i < n; ++i) f[i] = static_cast<int>(i % 6), u[i] = U(rng), v[i] = U(rng);
  std::vector<SurfaceSample> one(n), many(n);
  cc->eval_batch(f, u, v, one, {1});
  for (const int threads : {2, 3}) {
    cc->eval_batch(f, u, v, many, {threads});
    std::size_t differ = 0;
    for (std::size_t i = 0; i < n; ++i)
      differ +=
          !(one[i].p == many[i].p && one[i].p_u == many[i].p_u && one[i].p_vv == many[i].p_vv);
    CHECK(differ == 0);
  }
  for (std::size_t i = 0; i < n; i += 997) CHECK(one[i].p_uv == cc->eval(f[i], u[i], v[i]).p_uv);
  // Bad points in two pieces: the error is the first one's, however the threads meet them.
  f[15'000] = 99, u[9'000] = 2.5;
  for (const int threads : {1, 2, 3})
    CHECK_THROWS_WITH(cc->eval_batch(f, u, v, many, {threads}),
                      Catch::Contains("outside face 0's domain") && Catch::Contains("(2.5,"));
}
