// Randomized robustness: a million evaluations of every surface under every kind of bump, at
// random points and at the places where parametrizations break (poles, the cone's apex, a
// Bézier patch's collapsed edge, domain edges and corners, subnormal and nearly-one
// coordinates), through the scalar and the batch paths. Nothing may come out NaN or inf, and
// every normal must be unit to 1e-12.
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include <catch2/catch.hpp>

#include "test_common.hpp"
#include "wrinkle/bump/formula.hpp"
#include "wrinkle/surface/formula.hpp"

using namespace wrinkle;

namespace {

struct NamedSet {
  std::string name;
  SurfaceSet set;
};

std::vector<NamedSet> all_surfaces() {
  std::vector<NamedSet> s;
  for (const auto& ns : test::surface_specs()) s.push_back({ns.name, make_surface_set(ns.json)});
  // A closed surface of revolution (r = 0 at both ends: two poles) and a Bézier patch whose
  // whole v = 0 edge collapses to one point (J = 0 along it).
  s.push_back(
      {"revolution-closed",
       make_surface_set(R"({"type":"revolution","profile":[[0,-1],[1.3,-0.9],[1.3,0.9],[0,1]]})")});
  s.push_back({"bezier-collapsed", make_surface_set(R"({"type":"bezier","control_points":[
      [1,1,0],[1,1,0],[1,1,0],[1,1,0],[0,1,0.5],[1,1.2,0.8],[2,1,0.6],[3,1,0.1],
      [0,2,-0.3],[1,2,0.7],[2,2,1.1],[3,2,0.2],[0,3,0],[1,3,0.2],[2,3,-0.1],[3,3,0.3]]})")});
  s.push_back({"formula", single_face(make_formula_surface([](auto u, auto v) {
                 using std::cos;
                 using std::sin;
                 return std::array{u, v, 0.3 * sin(3 * u) * cos(2 * v) + 0.2 * u * v};
               }))});
  const std::string data = WRINKLE_TEST_DATA;
  s.push_back({"catmull-clark",
               make_surface_set(R"({"type":"subdivision","mesh":")" + data + R"(/cube.obj"})")});
  s.push_back({"loop", make_surface_set(R"({"type":"subdivision","scheme":"loop","mesh":")" + data +
                                        R"(/octahedron.obj"})")});
  // An open grid (boundary edges and corners) with its bump in texture space, and n-gons.
  s.push_back(
      {"grid-uv", make_surface_set(R"({"type":"subdivision","bump_coordinates":"uv","mesh":")" +
                                   data + R"(/grid.obj"})")});
  s.push_back(
      {"prism", make_surface_set(R"({"type":"subdivision","mesh":")" + data + R"(/prism.obj"})")});
  return s;
}

std::vector<test::NamedSpec> all_bumps() {
  std::vector<test::NamedSpec> b = test::bump_specs();
  b.push_back({"solid-marble",
               R"({"type":"solid","amplitude":0.04,"field":{"type":"marble","frequency":2}})"});
  b.push_back({"sum-scale", R"({"type":"sum","terms":[{"type":"scale","factor":3,"bump":
      {"type":"waves","amplitude":0.02,"fu":5,"fv":1}},{"type":"noise","amplitude":0.03,"frequency":7,"octaves":3}]})"});
  // Steep: slopes of ~30 in (u, v) and amplitudes beyond the curvature radius of the sphere
  // and torus, so the displaced surface folds. Normals must stay finite and unit regardless.
  b.push_back({"steep", R"({"type":"waves","amplitude":0.8,"fu":6,"fv":6})"});
  return b;
}

DisplacementPtr height_map_bump() {
  Image img(17, 13, 1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(0, 1);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) img.at(x, y, 0) = U(rng);
  return std::make_shared<HeightMap>(std::move(img), 0.05, Wrap::clamp_to_edge);
}

// Coordinates where parametrizations and interpolants have their edge cases.
constexpr double kSpecial[] = {0.0,
                               1.0,
                               0.5,
                               0.25,
                               std::numeric_limits<double>::denorm_min(),
                               std::numeric_limits<double>::min(),
                               1e-300,
                               1e-12,
                               1e-8,
                               0x1.fffffffffffffp-1,  // the double below 1
                               1 - 1e-12,
                               1 - 1e-8};

}  // namespace

TEST_CASE("A million random evaluations: finite outputs, unit normals to 1e-12",
          "[robustness][slow]") {
  const std::vector<NamedSet> surfaces = all_surfaces();
  std::vector<std::pair<std::string, DisplacementPtr>> bumps;
  for (const auto& b : all_bumps()) bumps.emplace_back(b.name, make_displacement(b.json));
  bumps.emplace_back("height-map", height_map_bump());
  bumps.emplace_back("formula", make_formula_displacement([](auto u, auto v) {
                       using std::exp;
                       using std::sin;
                       return 0.04 * sin(9 * u + 2 * v) * exp(-v);
                     }));
  const NormalMethod methods[] = {NormalMethod::exact, NormalMethod::first_order,
                                  NormalMethod::surface_gradient, NormalMethod::none};
  constexpr int kPoints = 1600;  // per surface × bump; about half the coordinates special
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> U(0, 1);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(std::size(kSpecial)) - 1);
  const auto coordinate = [&] { return U(rng) < 0.5 ? U(rng) : kSpecial[pick(rng)]; };
  std::size_t evaluations = 0, failures = 0;
  std::ostringstream log;  // the first failures, for the report
  for (const NamedSet& s : surfaces) {
    const bool loop = s.name == "loop";
    for (const auto& [bname, bump] : bumps) {
      std::vector<int> face(kPoints);
      std::vector<double> u(kPoints), v(kPoints);
      for (int i = 0; i < kPoints; ++i) {
        face[i] = std::uniform_int_distribution<int>(0, s.set.face_count() - 1)(rng);
        u[i] = coordinate();
        v[i] = coordinate();
        if (loop && u[i] + v[i] > 1) {  // Loop faces are triangles u + v ≤ 1
          u[i] = 1 - u[i];
          v[i] = 1 - v[i];
        }
      }
      std::vector<double> bound(kPoints);
      first_order_error_bound_batch(s.set, bump, face, u, v, bound);
      evaluations += kPoints;
      for (int i = 0; i < kPoints; ++i)
        if (!(std::isfinite(bound[i]) && bound[i] >= 0)) {
          if (++failures < 20)
            log << s.name << " / " << bname << " bound " << bound[i] << " at face " << face[i]
                << " (" << u[i] << ", " << v[i] << ")\n";
        }
      for (NormalMethod m : methods) {
        std::vector<Vec3> points(kPoints), normals(kPoints);
        displace_batch(s.set, bump, face, u, v, m, points, normals);
        evaluations += kPoints;
        for (int i = 0; i < kPoints; ++i) {
          // The scalar path too, on every fourth point (it is the batch path's reference).
          Vec3 scalar = normals[i];
          if (i % 4 == 0) {
            const Surface& f = s.set.face(face[i]);
            const DisplacementPtr fb = s.set.bump_for_face(bump, face[i]);
            scalar = displaced_normal(f, *fb, u[i], v[i], m);
            const Vec3 sp = displaced_point(f, *fb, u[i], v[i]);
            ++evaluations;
            if (!sp.allFinite() && ++failures < 20)
              log << s.name << " / " << bname << ": point " << sp.transpose() << "\n";
          }
          const bool ok = points[i].allFinite() && normals[i].allFinite() && scalar.allFinite() &&
                          std::abs(normals[i].norm() - 1) <= 1e-12 &&
                          std::abs(scalar.norm() - 1) <= 1e-12;
          if (!ok) {
            if (++failures < 20)
              log << s.name << " / " << bname << " / " << to_string(m) << " at face " << face[i]
                  << " (" << u[i] << ", " << v[i] << "): point " << points[i].transpose()
                  << ", normal " << normals[i].transpose() << ", scalar " << scalar.transpose()
                  << "\n";
          }
        }
      }
    }
  }
  INFO(evaluations << " evaluations over " << surfaces.size() << " surfaces x " << bumps.size()
                   << " bumps");
  CHECK(evaluations >= 1'000'000);
  INFO(log.str());
  CHECK(failures == 0);
}

TEST_CASE("Parameters at the ends of the accepted range evaluate finitely", "[robustness]") {
  // core/limits.hpp: |x| ≤ 1e30, positive parameters ≥ 1e-30. Just outside, constructors refuse.
  CHECK_THROWS_WITH(make_surface(R"({"type":"sphere","radius":1e31})"),
                    Catch::Contains("magnitude at most 1e30"));
  CHECK_THROWS_WITH(make_surface(R"({"type":"cone","radius":1,"height":1e-31})"),
                    Catch::Contains("at least 1e-30"));
  CHECK_THROWS_WITH(make_displacement(R"({"type":"waves","amplitude":2e30,"fu":1,"fv":1})"),
                    Catch::Contains("bump.amplitude: must have magnitude at most 1e30"));
  const std::vector<std::string> surfaces = {
      R"({"type":"sphere","radius":1e30})",
      R"({"type":"sphere","radius":1e-30})",
      R"({"type":"torus","major_radius":1e30,"minor_radius":1e-30})",
      R"({"type":"cone","radius":1e-30,"height":1e30})",
      R"({"type":"paraboloid","curvature":1e30})",
      R"({"type":"bezier","control_points":[[0,0,0],[1e30,0,0],[2e29,0,-1e30],[3e29,0,1],
        [0,1e30,0],[1,1,1],[2,1,8e29],[3,1,0],[0,2,-3],[-1e30,2,7],[2,2,1],[3,2,2e29],
        [0,3e29,0],[1,3,2],[2,3,-1],[1e30,1e30,1e30]]})",
  };
  const std::vector<std::string> bumps = {
      R"({"type":"waves","amplitude":1e30,"fu":1e30,"fv":3})",
      R"({"type":"waves","amplitude":1e-30,"fu":1e-30,"fv":1e30})",
      R"({"type":"gaussian","amplitude":1e30,"u0":0.5,"v0":0.5,"sigma":1e-30})",
      R"({"type":"noise","amplitude":1e30,"frequency":1e25,"octaves":16,"lacunarity":2,"gain":0.5})",
      R"({"type":"noise","amplitude":1e-30,"frequency":1e-30,"octaves":16,"lacunarity":100,"gain":100})",
      R"({"type":"solid","amplitude":1e30,"field":{"type":"fbm","frequency":1e30,"octaves":1}})",
      R"({"type":"solid","amplitude":1e-30,"field":{"type":"marble","frequency":1e-30,"stripes":1e30}})",
      R"({"type":"solid","amplitude":1e30,"field":{"type":"checker","size":1e-30}})",
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  std::size_t bad = 0, n = 0;
  for (const auto& sj : surfaces) {
    const SurfaceSet s = make_surface_set(sj);
    for (const auto& bj : bumps) {
      const DisplacementPtr b = make_displacement(bj);
      std::vector<double> u(400), v(400);
      for (std::size_t i = 0; i < u.size(); ++i)
        u[i] = i < 40 ? kSpecial[i % std::size(kSpecial)] : U(rng), v[i] = U(rng);
      for (NormalMethod m :
           {NormalMethod::exact, NormalMethod::first_order, NormalMethod::surface_gradient}) {
        std::vector<Vec3> p(u.size()), nn(u.size());
        displace_batch(s, b, {}, u, v, m, p, nn);
        for (std::size_t i = 0; i < u.size(); ++i, ++n) {
          const bool ok =
              p[i].allFinite() && nn[i].allFinite() && std::abs(nn[i].norm() - 1) <= 1e-12;
          if (!ok && ++bad < 5)
            UNSCOPED_INFO(sj << " / " << bj << " / " << to_string(m) << " at (" << u[i] << ", "
                             << v[i] << "): " << p[i].transpose() << " n " << nn[i].transpose()
                             << " norm-1 " << nn[i].norm() - 1);
        }
      }
    }
  }
  INFO(n << " evaluations");
  CHECK(bad == 0);
}

TEST_CASE("The plane far from its texture square: bumps and maps stay defined", "[robustness]") {
  // The plane is defined on all of R²; lattice and texel indices there must not overflow (UB).
  const SurfaceSet plane = make_surface_set(R"({"type":"plane"})");
  std::vector<std::pair<std::string, DisplacementPtr>> bumps;
  for (const auto& b : all_bumps()) bumps.emplace_back(b.name, make_displacement(b.json));
  bumps.emplace_back("height-map", height_map_bump());
  const double far[] = {1e300, -1e300, 3e18, -9.3e18, 1e15, -2.5e9, 2.5e9, 1e7};
  std::vector<double> u, v;
  for (double a : far)
    for (double b : far) u.push_back(a), v.push_back(b);
  std::size_t bad = 0;
  for (const auto& [name, b] : bumps)
    for (NormalMethod m : {NormalMethod::exact, NormalMethod::first_order}) {
      std::vector<Vec3> p(u.size()), nn(u.size());
      displace_batch(plane, b, {}, u, v, m, p, nn);
      for (std::size_t i = 0; i < u.size(); ++i)
        if (!(p[i].allFinite() && nn[i].allFinite() && std::abs(nn[i].norm() - 1) <= 1e-12) &&
            ++bad < 5)
          UNSCOPED_INFO(name << " at (" << u[i] << ", " << v[i] << ")");
    }
  CHECK(bad == 0);
}
