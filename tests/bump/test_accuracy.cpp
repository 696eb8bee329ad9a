#include <array>
#include <random>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

// The theorem of docs/MATH.md §3, made executable: first-order error O(ε²), the course's printed
// formula O(ε), and the a-priori bound ≥ the error everywhere and within 3× of it.
TEST_CASE("Convergence: first-order slope 2, printed course formula slope 1", "[accuracy]") {
  for (const char* surface : {"sphere", "torus", "cylinder", "paraboloid"}) {
    for (const char* bump : {"waves", "gaussian"}) {
      std::string sj, bj;
      for (const auto& s : test::surface_specs())
        if (s.name == surface) sj = s.json;
      for (const auto& b : test::bump_specs())
        if (b.name == bump) bj = b.json;
      const AccuracyReport r = accuracy_study(*make_surface(sj), make_displacement(bj), 24);
      INFO(surface << " + " << bump << ": slope " << r.slope << ", course slope "
                   << r.course_slope);
      CHECK(r.slope == Approx(2).margin(0.05));
      CHECK(r.course_slope == Approx(1).margin(0.05));
      CHECK(r.first_order_error.max > 0);
    }
  }
}

TEST_CASE("Error bound is at least the true error and within 1 % of it", "[accuracy][bound]") {
  // The bound is tan θ of the true angle θ, in closed form (normals.hpp), plus rounding
  // allowances: bound/error = tan θ / θ ≈ 1 + θ²/3. Before issue 15 it used the worst case over
  // directions and reached 9x (waves) and 28x (noise) near the cone's apex.
  for (const auto& s : test::surface_specs()) {
    for (const auto& b : test::bump_specs()) {
      const AccuracyReport r = accuracy_study(*make_surface(s.json), make_displacement(b.json), 48);
      INFO(s.name << " + " << b.name << ": max bound/error " << r.max_bound_ratio << ", max error "
                  << r.first_order_error.max);
      CHECK(r.bound_violations == 0);
      if (s.name != "plane") CHECK(r.max_bound_ratio >= 1.0);
      // tan θ/θ at the largest error, and the 2e-15 rad rounding allowance relative to the
      // smallest error the study counts (1e-12): 0.002.
      const double t = r.first_order_error.max;
      if (t > 0) CHECK(r.max_bound_ratio <= std::tan(t) / t * (1 + 1e-6) + 0.0021);
    }
  }
}

namespace {
// Over (face, u, v): the bound is ≥ the error everywhere, and ≤ tan θ (1 + 1e-6) + 3e-15 (the
// rounding allowances) for the error θ. Returns the largest bound/error where θ > 1e-12 rad.
double check_bound(const SurfaceSet& set, const DisplacementPtr& bump,
                   const std::vector<std::array<double, 3>>& points) {
  double worst = 0;
  int checked = 0;
  for (const auto& [fd, u, v] : points) {
    const int f = static_cast<int>(fd);
    const DisplacementPtr b = set.bump_for_face(bump, f);
    const double err =
        angle_between(displaced_normal(set.face(f), *b, u, v, NormalMethod::first_order),
                      displaced_normal(set.face(f), *b, u, v, NormalMethod::exact));
    const double bound = first_order_error_bound(set.face(f), *b, u, v);
    INFO("face " << f << " (" << u << ", " << v << "): error " << err << ", bound " << bound);
    REQUIRE(bound >= err);
    REQUIRE(bound < kPi);
    CHECK(bound <= std::tan(err) * (1 + 1e-6) + 3e-15);
    if (err > 1e-12) {
      worst = std::max(worst, bound / err);
      ++checked;
    }
  }
  CHECK(checked > static_cast<int>(points.size()) / 2);
  return worst;
}
}  // namespace

TEST_CASE("The bound is tight near the sphere's poles", "[accuracy][bound][issue15]") {
  // Issue 15.14: sphere + 4-octave noise, bound/error 24,459 within 2e-6 of the poles (1.5e5
  // measured here before). There |∇_S d| grows like 1/sin θ and W∇d is parallel to ∇d, which
  // the worst-case margin ignored; the bound now follows the direction and stays ≤ tan θ/θ.
  const SurfaceSet sphere = make_surface_set(R"({"type":"sphere","radius":1})");
  const DisplacementPtr noise =
      make_displacement(R"({"type":"noise","amplitude":0.02,"frequency":4,"octaves":4,"seed":3})");
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<std::array<double, 3>> points;
  for (int k = 0; k < 4000; ++k) {
    const double e = std::pow(10.0, -7 + 5 * U(rng));  // 1e-7 … 1e-2 from a pole
    points.push_back({0, U(rng), k % 2 ? e : 1 - e});
  }
  const double worst = check_bound(sphere, noise, points);
  INFO("worst bound/error " << worst);
  CHECK(worst < 1.001);
}

TEST_CASE("The bound is finite and tight near the creases of a subdivision cube",
          "[accuracy][bound][subdivision][issue15]") {
  // Issue 15.14: near creases the curvature is large, |d| max|κ| ≥ 1 made the bound π (75 of
  // 18,000 points here) and elsewhere up to 52x (364x in the issue) the error, though the
  // offset surface did not fold: only the curvature along W∇d, and its sign, matter.
  const SurfaceSet cube = make_surface_set(R"({"type":"subdivision","mesh":")" +
                                           std::string(WRINKLE_TEST_DATA) + R"(/creased.obj"})");
  const DisplacementPtr noise =
      make_displacement(R"({"type":"noise","amplitude":0.05,"frequency":2,"octaves":2,"seed":3})");
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<std::array<double, 3>> points;
  for (int f = 0; f < cube.face_count(); ++f)
    for (int k = 0; k < 600; ++k) {
      double u = U(rng), v = U(rng);
      if (k % 3 == 0) u = std::pow(10.0, -6 + 5 * U(rng));  // up to 1e-6 from an edge
      if (k % 3 == 1) v = 1 - std::pow(10.0, -6 + 5 * U(rng));
      points.push_back({static_cast<double>(f), u, v});
    }
  const double worst = check_bound(cube, noise, points);
  INFO("worst bound/error " << worst);
  CHECK(worst < 1.02);
}

TEST_CASE("loglog_slope recovers a power law", "[accuracy]") {
  std::vector<double> x, y;
  for (int k = 0; k < 10; ++k)
    x.push_back(std::pow(10.0, -k / 3.0)), y.push_back(5 * std::pow(x.back(), 1.7));
  CHECK(loglog_slope(x, y) == Approx(1.7).epsilon(1e-12));
}
