// wrinkle/bump/accuracy.hpp — how far the first-order normal is from the exact one.
//
// Over an N×N grid of cell centers of the surface's domain:
//   first-order error  ∠(n'_first, n'_exact)
//   error bound        first_order_error_bound (bump/normals.hpp), and its ratio to the error
//   perturbation       ∠(n, n'_exact), how far the bump tilts the normal
//   course error       ∠(course-printed formula, n'_exact)
// and the log-log slope of the max first-order (and course) error when the bump is scaled
// by ε over 13 log-spaced values in [1e-4, 1e-1] (the theorem of docs/MATH.md §3: slope 2 on
// curved surfaces; 1 for the printed course formula). Angles atan2-based, in radians.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/bump/normals.hpp"
#include "wrinkle/core/threads.hpp"
#include "wrinkle/surface/surface.hpp"

namespace wrinkle {
inline namespace bump {

struct AngleStats {
  double max = 0, median = 0;
};

struct AccuracyReport {
  int grid = 0;
  std::size_t points = 0;
  AngleStats first_order_error;
  AngleStats error_bound;
  AngleStats perturbation;
  AngleStats course_error;
  bool has_bound = true;  ///< false on shaded surfaces (meshes with normals): no bound exists
  std::size_t bound_violations = 0;  ///< points where bound < error (should be 0)
  double max_bound_ratio = 0;        ///< max bound/error over points with error > 1e-12
  std::vector<double> eps;           ///< scale factors of the convergence study
  std::vector<double> eps_error;     ///< max first-order error at each ε
  std::vector<double> eps_course;    ///< max course-formula error at each ε
  double slope = 0;                  ///< fitted log-log slope of eps_error
  double course_slope = 0;           ///< fitted log-log slope of eps_course
};

/// Runs the study above; `grid` ≥ 2 (ArgumentError otherwise).
AccuracyReport accuracy_study(const Surface& surface, const DisplacementPtr& bump, int grid,
                              const BatchSettings& settings = {});

/// The study over any n points: `normals(bump, method, out)` fills out (size n) with the
/// normals at the points for that bump, `bound(bump, out)` the error bounds. Used for
/// multi-face surfaces (bump/surface_set.hpp).
using StudyNormals = std::function<void(const DisplacementPtr&, NormalMethod, std::span<Vec3>)>;
using StudyBound = std::function<void(const DisplacementPtr&, std::span<double>)>;
AccuracyReport accuracy_study(std::size_t n, const DisplacementPtr& bump,
                              const StudyNormals& normals, const StudyBound& bound);

/// The report as JSON: {"grid", "points", "first_order_error": {"max", "median"} (radians),
/// "error_bound", "perturbation", "course_error", "bound_violations", "max_bound_ratio",
/// "convergence": {"eps": […], "first_order": […], "course": […]}, "slope", "course_slope"}.
std::string accuracy_report_json(const AccuracyReport& report);

/// Least-squares slope of log(y) against log(x), over entries with x, y > 0.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace bump
}  // namespace wrinkle
