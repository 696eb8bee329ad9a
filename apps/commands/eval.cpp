// wrinkle eval --surface SPEC --bump SPEC [--method M] [--input FILE]
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "point_input.hpp"
#include "wrinkle/wrinkle.hpp"

namespace wrinkle::cli {

namespace eval_command {

struct Options {
  std::string surface, bump, method = "exact", input;
};

void print_row(std::FILE* out, const Vec3& a, const Vec3& b) {
  std::fprintf(out, "%.17g %.17g %.17g %.17g %.17g %.17g\n", a.x(), a.y(), a.z(), b.x(), b.y(),
               b.z());
}

int run(const Options& o) {
  const SurfaceSet surface = make_surface_set(read_spec_argument(o.surface));
  const DisplacementPtr bump = make_displacement(read_spec_argument(o.bump));
  const NormalMethod method = parse_normal_method(o.method);
  const bool with_face = surface.face_count() > 1 || surface.subdivision || surface.mesh;
  InputPoints pts;
  if (o.input.empty() || o.input == "-") {
    pts = read_points(std::cin, "<stdin>", with_face);
  } else {
    std::ifstream f(o.input);
    if (!f) throw Error("cannot open input file '" + o.input + "'");
    pts = read_points(f, o.input, with_face);
  }
  for (std::size_t i = 0; i < pts.face.size(); ++i)
    if (pts.face[i] >= surface.face_count())
      throw Error("input point " + std::to_string(i + 1) + ": face " + std::to_string(pts.face[i]) +
                  " out of range (the surface has " + std::to_string(surface.face_count()) +
                  " faces)");
  std::vector<Vec3> points(pts.u.size()), normals(pts.u.size());
  displace_batch(surface, bump, pts.face, pts.u, pts.v, method, points, normals);
  for (std::size_t i = 0; i < points.size(); ++i) print_row(stdout, points[i], normals[i]);
  if (std::fflush(stdout) != 0) throw Error("cannot write the output");
  return 0;
}

}  // namespace eval_command

Command add_eval(CLI::App& app) {
  using namespace eval_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("eval",
                                     "Displaced points and normals: reads lines \"u v\" (\"face u "
                                     "v\" on subdivision and mesh surfaces), "
                                     "prints \"x y z nx ny nz\" (%.17g)");
  sub->add_option("--surface", o->surface, kSurfaceHelp)->required();
  sub->add_option("--bump", o->bump, kBumpHelp)->required();
  sub->add_option("--method", o->method,
                  "exact | first-order | surface-gradient | finite-difference | none")
      ->check(CLI::IsMember(kNormalMethodNames.names()))
      ->capture_default_str();
  sub->add_option("--input", o->input, "file of \"u v\" lines (default: standard input)");
  return {sub, [o] { return run(*o); }};
}

}  // namespace wrinkle::cli
