// wrinkle bake --surface SPEC --bump SPEC --size N [--bits 8|16] [--convention opengl|directx]
//              [--method exact|first-order] [--resolution N] -o map.png
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "wrinkle/wrinkle.hpp"

namespace wrinkle::cli {

namespace bake_command {

struct Options {
  std::string surface, bump, convention = "opengl", method = "first-order", output;
  int size = 256, bits = 8, resolution = 16;
};

int run(const Options& opt) {
  const SurfaceSet surface = make_surface_set(read_spec_argument(opt.surface));
  const DisplacementPtr spec_bump = make_displacement(read_spec_argument(opt.bump));
  const NormalMethod method = parse_normal_method(opt.method);
  const NormalMapConvention convention = kNormalMapConventionNames.parse(opt.convention);
  if (surface.face_count() == 1) {  // over the face's (u, v) domain, in its own frame
    BakeOptions o;
    o.width = o.height = opt.size;
    o.method = method;
    o.convention = convention;
    write_png(opt.output, bake_normal_map(surface.face(0), surface.bump_for_face(spec_bump, 0), o),
              opt.bits);
    std::fprintf(stderr, "wrinkle: wrote %s: %d x %d, %d-bit, %s convention\n", opt.output.c_str(),
                 opt.size, opt.size, opt.bits, opt.convention.c_str());
    return 0;
  }
  // Several faces: into the atlas of the mesh `wrinkle export` writes at this resolution, against
  // that mesh's own frame (texture/atlas_bake.hpp).
  AtlasOptions layout;
  layout.size = opt.size;
  const Atlas atlas(surface, layout);
  EngineAssetOptions o;
  o.resolution = opt.resolution;
  o.map.size = opt.size;
  o.map.method = method;
  o.map.convention = convention;
  const AtlasBake bake = make_engine_asset(surface, spec_bump, o).bake;
  warn_singular(bake, opt.resolution);
  write_png(opt.output, bake.map, opt.bits);
  std::fprintf(stderr,
               "wrinkle: wrote %s: %d x %d, %d-bit, %s convention, %d faces in the %s atlas, "
               "against the frame of the mesh at --resolution %d (%zu texels covered, %zu "
               "dilated)\n",
               opt.output.c_str(), opt.size, opt.size, opt.bits, opt.convention.c_str(),
               surface.face_count(),
               atlas.kind() == Atlas::Kind::generated ? "generated" : "surface's own",
               opt.resolution, bake.covered, bake.dilated);
  if (atlas.kind() == Atlas::Kind::generated)
    std::fprintf(stderr,
                 "wrinkle: note: the surface has no UVs of its own; the map fits the mesh that "
                 "'wrinkle export' or 'wrinkle tessellate' writes with --resolution %d (and "
                 "--map-size %d)\n",
                 opt.resolution, opt.size);
  return 0;
}

}  // namespace bake_command

Command add_bake(CLI::App& app) {
  using namespace bake_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "bake",
      "Bake the tangent-space normal map of a displacement over a surface (PNG): over a one-face "
      "surface's domain, or into a multi-face surface's atlas");
  sub->add_option("--surface", o->surface, kSurfaceHelp)->required();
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
  sub->add_option("--resolution", o->resolution,
                  "several faces: the mesh whose atlas and frame the map is baked for (grid "
                  "cells per face side, as for export)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "output PNG")->required();
  return {sub, [o] { return run(*o); }};
}

}  // namespace wrinkle::cli
