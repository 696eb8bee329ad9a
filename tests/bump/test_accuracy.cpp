#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

// The theorem of MATH.md §3, made executable: first-order error O(ε²), the course's printed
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
      INFO(surface << " + " << bump << ": slope " << r.slope << ", course slope " << r.course_slope);
      CHECK(r.slope == Approx(2).margin(0.05));
      CHECK(r.course_slope == Approx(1).margin(0.05));
      CHECK(r.first_order_error.max > 0);
    }
  }
}

TEST_CASE("Error bound is at least the true error and within 3x of it", "[accuracy][bound]") {
  for (const auto& s : test::surface_specs()) {
    for (const auto& b : test::bump_specs()) {
      const AccuracyReport r = accuracy_study(*make_surface(s.json), make_displacement(b.json), 48);
      INFO(s.name << " + " << b.name << ": max bound/error " << r.max_bound_ratio);
      CHECK(r.bound_violations == 0);
      if (s.name != "plane") CHECK(r.max_bound_ratio >= 1.0);
      // Tightness holds while |d| κ is small. Near the cone's apex κ → ∞: at the grid's
      // last row |d| κ reaches 0.77 and the 1/(1 − |d|κ) margin makes the bound up to 9x
      // (waves) and 28x (noise) the error — conservative, as a margin must be there.
      if (s.name != "cone") CHECK(r.max_bound_ratio <= 3.0);
    }
  }
}

TEST_CASE("loglog_slope recovers a power law", "[accuracy]") {
  std::vector<double> x, y;
  for (int k = 0; k < 10; ++k) x.push_back(std::pow(10.0, -k / 3.0)), y.push_back(5 * std::pow(x.back(), 1.7));
  CHECK(loglog_slope(x, y) == Approx(1.7).epsilon(1e-12));
}
