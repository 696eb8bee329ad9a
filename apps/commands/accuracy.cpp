// wrinkle accuracy --surface SPEC --bump SPEC [--grid N] [--json report.json]
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "wrinkle/wrinkle.hpp"

namespace wrinkle::cli {

namespace accuracy_command {

struct Options {
  std::string surface, bump, json;
  int grid = 64;
};

int run(const Options& o) {
  const SurfaceSet surface = make_surface_set(read_spec_argument(o.surface));
  const DisplacementPtr bump = make_displacement(read_spec_argument(o.bump));
  const AccuracyReport r = accuracy_study(surface, bump, o.grid);
  if (!o.json.empty())
    write_file(o.json, accuracy_report_json(r));  // first: a failure prints nothing
  std::printf("surface %s (%d face%s), bump %s, %d x %d grid per face (%zu points)\n",
              surface.subdivision ? "subdivision"
              : surface.mesh      ? "mesh"
                                  : surface.faces[0]->type().c_str(),
              surface.face_count(), surface.face_count() == 1 ? "" : "s", bump->type().c_str(),
              o.grid, o.grid, r.points);
  std::printf("%-34s %14s %14s %12s %12s\n", "angle", "max [rad]", "median [rad]", "max [deg]",
              "median [deg]");
  const auto row = [](const char* name, const AngleStats& s) {
    std::printf("%-34s %14.6e %14.6e %12.6g %12.6g\n", name, s.max, s.median, degrees(s.max),
                degrees(s.median));
  };
  row("first-order vs exact (error)", r.first_order_error);
  if (r.has_bound) row("error bound", r.error_bound);
  row("n vs exact (perturbation)", r.perturbation);
  row("course formula vs exact", r.course_error);
  if (r.has_bound)
    std::printf("bound >= error at every point: %s (%zu violations); max bound/error %.6f\n",
                r.bound_violations == 0 ? "yes" : "NO", r.bound_violations, r.max_bound_ratio);
  else
    std::printf(
        "error bound: none (the normals are shading normals: with d = 0 the exact normal "
        "is the facet's)\n");
  std::printf(
      "log-log slope of max error vs amplitude scale eps in [1e-4, 1e-1]: first-order %.4f, "
      "course formula %.4f\n",
      r.slope, r.course_slope);
  return 0;
}

}  // namespace accuracy_command

Command add_accuracy(CLI::App& app) {
  using namespace accuracy_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "accuracy",
      "Angles between first-order and exact normals over a grid on every face, the error bound, "
      "and the convergence slope");
  sub->add_option("--surface", o->surface, kSurfaceHelp)->required();
  sub->add_option("--bump", o->bump, kBumpHelp)->required();
  sub->add_option("--grid", o->grid, "grid points per side")
      ->check(CLI::Range(2, 4096))
      ->capture_default_str();
  sub->add_option("--json", o->json, "also write the report as JSON to this file");
  return {sub, [o] { return run(*o); }};
}

}  // namespace wrinkle::cli
