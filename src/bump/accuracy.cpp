#include "wrinkle/bump/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "../core/detail/parallel.hpp"
#include "wrinkle/bump/normals.hpp"
#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/math.hpp"

namespace wrinkle::bump {

double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!(x[i] > 0 && y[i] > 0)) continue;
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a, sy += b, sxx += a * a, sxy += a * b, ++n;
  }
  if (n < 2) return 0;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

namespace {

AngleStats stats(std::vector<double> a) {
  AngleStats s;
  if (a.empty()) return s;
  s.max = *std::max_element(a.begin(), a.end());
  const std::size_t mid = a.size() / 2;
  std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(mid), a.end());
  s.median = a[mid];
  if (a.size() % 2 == 0) {
    const double lower = *std::max_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(mid));
    s.median = 0.5 * (s.median + lower);
  }
  return s;
}

std::vector<double> angles(std::span<const Vec3> a, std::span<const Vec3> b) {
  std::vector<double> r(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) r[i] = angle_between(a[i], b[i]);
  return r;
}

}  // namespace

AccuracyReport accuracy_study(std::size_t n, const DisplacementPtr& bump,
                              const StudyNormals& normals, const StudyBound& bound_of) {
  std::vector<Vec3> exact(n), first(n), course(n), base(n);
  std::vector<double> bound(n);
  const auto run = [&](const DisplacementPtr& b) {
    normals(b, NormalMethod::exact, exact);
    normals(b, NormalMethod::first_order, first);
    normals(b, NormalMethod::course_printed, course);
  };

  AccuracyReport r;
  r.points = n;
  run(bump);
  normals(bump, NormalMethod::none, base);
  bound_of(bump, bound);
  const std::vector<double> err = angles(first, exact);
  for (std::size_t k = 0; k < n; ++k) {
    if (bound[k] < err[k]) ++r.bound_violations;
    if (err[k] > 1e-12) r.max_bound_ratio = std::max(r.max_bound_ratio, bound[k] / err[k]);
  }
  r.first_order_error = stats(err);
  r.has_bound = std::none_of(bound.begin(), bound.end(), [](double b) { return std::isnan(b); });
  if (r.has_bound) r.error_bound = stats(bound);
  r.perturbation = stats(angles(base, exact));
  r.course_error = stats(angles(course, exact));

  for (int k = 0; k < 13; ++k) {
    const double eps = std::pow(10.0, -4.0 + 3.0 * k / 12.0);
    run(std::make_shared<Scaled>(eps, bump));
    r.eps.push_back(eps);
    r.eps_error.push_back(stats(angles(first, exact)).max);
    r.eps_course.push_back(stats(angles(course, exact)).max);
  }
  r.slope = loglog_slope(r.eps, r.eps_error);
  r.course_slope = loglog_slope(r.eps, r.eps_course);
  return r;
}

AccuracyReport accuracy_study(const Surface& surface, const DisplacementPtr& bump, int grid,
                              const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  if (grid < 2) throw ArgumentError("accuracy_study: grid must be at least 2");
  const Domain d = surface.domain();
  const std::size_t n = static_cast<std::size_t>(grid) * static_cast<std::size_t>(grid);
  std::vector<double> u(n), v(n);
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      const std::size_t k = static_cast<std::size_t>(j * grid + i);
      u[k] = d.u0 + (i + 0.5) / grid * d.u_extent();
      v[k] = d.v0 + (j + 0.5) / grid * d.v_extent();
    }
  AccuracyReport r = accuracy_study(
      n, bump,
      [&](const DisplacementPtr& b, NormalMethod m, std::span<Vec3> out) {
        displace_batch(surface, *b, u, v, m, {}, out);
      },
      [&](const DisplacementPtr& b, std::span<double> out) {
        first_order_error_bound_batch(surface, *b, u, v, out);
      });
  r.grid = grid;
  return r;
}

std::string accuracy_report_json(const AccuracyReport& r) {
  const auto stats = [](const AngleStats& a) {
    return nlohmann::json{{"max", a.max}, {"median", a.median}};
  };
  const nlohmann::json j = {
      {"grid", r.grid},
      {"points", r.points},
      {"first_order_error", stats(r.first_order_error)},
      {"error_bound", r.has_bound ? stats(r.error_bound) : nlohmann::json(nullptr)},
      {"perturbation", stats(r.perturbation)},
      {"course_error", stats(r.course_error)},
      {"bound_violations",
       r.has_bound ? nlohmann::json(r.bound_violations) : nlohmann::json(nullptr)},
      {"max_bound_ratio",
       r.has_bound ? nlohmann::json(r.max_bound_ratio) : nlohmann::json(nullptr)},
      {"convergence", {{"eps", r.eps}, {"first_order", r.eps_error}, {"course", r.eps_course}}},
      {"slope", r.slope},
      {"course_slope", r.course_slope}};
  return j.dump(2) + "\n";
}

}  // namespace wrinkle::bump
