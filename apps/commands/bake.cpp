// wrinkle bake --surface SPEC --bump SPEC --size N [--bits 8|16] [--convention opengl|directx]
//              [--method exact|first-order] -o map.png
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "wrinkle/wrinkle.hpp"

namespace wrinkle::cli {

namespace {

struct Options {
  std::string surface, bump, convention = "opengl", method = "first-order", output;
  int size = 256, bits = 8;
};

int run(const Options& opt) {
  const SurfaceSet surface = make_surface_set(read_spec_argument(opt.surface));
  if (surface.face_count() != 1)
    throw Error("bake: the surface has " + std::to_string(surface.face_count()) +
                " faces; normal maps are baked over a one-face surface's (u, v) domain");
  const DisplacementPtr bump =
      surface.bump_for_face(make_displacement(read_spec_argument(opt.bump)), 0);
  BakeOptions o;
  o.width = o.height = opt.size;
  o.method = parse_normal_method(opt.method);
  o.convention = kNormalMapConventionNames.parse(opt.convention);
  write_png(opt.output, bake_normal_map(surface.face(0), bump, o), opt.bits);
  std::fprintf(stderr, "wrinkle: wrote %s: %d x %d, %d-bit, %s convention\n", opt.output.c_str(),
               opt.size, opt.size, opt.bits, opt.convention.c_str());
  return 0;
}

}  // namespace

Command add_bake(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "bake", "Bake the tangent-space normal map of a displacement over a surface (PNG)");
  sub->add_option("--surface", o->surface, "surface spec (one face): JSON text or @file.json")
      ->required();
  sub->add_option("--bump", o->bump, kBumpHelp)->required();
  sub->add_option("--size", o->size, "map width and height in texels")
      ->check(CLI::Range(1, 16384))
      ->capture_default_str();
  sub->add_option("--bits", o->bits, "bits per channel")
      ->check(CLI::IsMember({8, 16}))
      ->capture_default_str();
  sub->add_option("--convention", o->convention, "opengl (+Y up) or directx (green flipped)")
      ->check(CLI::IsMember(kNormalMapConventionNames.names()))
      ->capture_default_str();
  sub->add_option("--method", o->method, "exact | first-order")
      ->check(CLI::IsMember({std::string(to_string(NormalMethod::exact)),
                             std::string(to_string(NormalMethod::first_order))}))
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "output PNG")->required();
  return {sub, [o] { return run(*o); }};
}

}  // namespace wrinkle::cli
