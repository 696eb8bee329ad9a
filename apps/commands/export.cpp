// wrinkle export --surface SPEC [--bump SPEC] [--displace] --resolution N [--map-size M]
//                [--map-bits 8|16] [--convention opengl|directx] [--report] -o out.glb|out.gltf
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "wrinkle/wrinkle.hpp"

namespace wrinkle::cli {

namespace export_command {

struct Options {
  std::string surface, bump, convention = "opengl", output;
  bool displace = false, report = false;
  int resolution = 16, map_size = 0, map_bits = 8;
};

void print_stats(const char* what, const AngleSummary& s) {
  std::printf("  %-38s max %9.5f°  median %9.5f°  p99 %9.5f°\n", what, s.max, s.median, s.p99);
}

int run(const Options& opt) {
  const std::string ext = lower_extension(opt.output);
  if (ext != ".glb" && ext != ".gltf")
    throw Error("export: the output must be .glb or .gltf, got " + opt.output);
  const SurfaceSet surface = make_surface_set(read_spec_argument(opt.surface));
  DisplacementPtr bump;
  if (!opt.bump.empty()) bump = make_displacement(read_spec_argument(opt.bump));
  if (opt.displace && !bump) throw Error("export: --displace needs --bump");
  if (bump && !opt.displace && opt.map_size == 0)
    throw Error(
        "export: --bump without --displace needs --map-size: the bump goes into the normal map "
        "(or give --displace to put it into the geometry)");
  if (opt.report && opt.map_size == 0) throw Error("export: --report needs --map-size");
  const NormalMapConvention convention = kNormalMapConventionNames.parse(opt.convention);
  EngineAssetOptions o;
  o.resolution = opt.resolution;
  o.displace = opt.displace;
  o.map.size = opt.map_size;
  o.map.convention = convention;
  o.map.method = reference_method(surface);
  o.map.keep_samples = opt.report;
  EngineAsset asset = make_engine_asset(surface, bump, o);
  const EngineLossReport report =
      opt.report ? engine_loss_report(surface, bump, asset) : EngineLossReport{};
  warn_singular(asset.bake, opt.resolution);
  GltfExport out;
  out.mesh = std::move(asset.tessellation.mesh);
  out.normal_map = std::move(asset.bake.map);
  out.normal_map_bits = opt.map_bits;
  write_gltf(opt.output, out);
  std::fprintf(stderr, "wrinkle: wrote %s: %zu vertices, %zu triangles", opt.output.c_str(),
               out.mesh.positions.size(), out.mesh.triangles.size());
  if (opt.map_size > 0)
    std::fprintf(stderr, ", %d x %d %d-bit normal map (%s)", opt.map_size, opt.map_size,
                 opt.map_bits, opt.convention.c_str());
  std::fprintf(stderr, "\n");
  if (convention == NormalMapConvention::directx && opt.map_size > 0)
    std::fprintf(stderr,
                 "wrinkle: note: glTF's normalTexture is OpenGL-convention; a glTF viewer will "
                 "decode this DirectX map with green inverted\n");
  if (opt.report) {
    std::printf("engine loss over %zu texel centers (angle to the %s):\n", report.texels,
                o.map.method == NormalMethod::exact
                    ? "exact normal"
                    : "first-order normal of the shading normals, the reference on a mesh");
    for (const EngineLoss* l : {&report.bits8, &report.bits16}) {
      const std::string what = std::to_string(l->bits) + "-bit map, decoded in the mesh frame";
      print_stats(what.c_str(), l->angle);
      std::printf("  %-38s %9.5f°\n", (std::to_string(l->bits) + "-bit quantization bound").c_str(),
                  l->bound);
    }
    print_stats("between texel centers (bilinear)", report.interpolation);
    print_stats("in an orthonormalized frame", report.frame);
    if (report.first_order.count > 0) print_stats("first-order normal (Blinn)", report.first_order);
  }
  return 0;
}

}  // namespace export_command

Command add_export(CLI::App& app) {
  using namespace export_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Write a surface as glTF 2.0 (.glb/.gltf): welded mesh, atlas UVs, MikkTSpace tangents, "
      "and optionally a normal map baked against the mesh's own frame");
  sub->add_option("--surface", o->surface, kSurfaceHelp)->required();
  sub->add_option("--bump", o->bump, kBumpHelp);
  sub->add_flag("--displace", o->displace,
                "put the bump into the geometry (the map then carries what the mesh cannot "
                "resolve)");
  sub->add_option("--resolution", o->resolution, "grid cells per face side")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  sub->add_option("--map-size", o->map_size, "bake a map of this many texels a side")
      ->check(CLI::Range(16, 16384));
  sub->add_option("--map-bits", o->map_bits, "bits per channel of the map")
      ->check(CLI::IsMember({8, 16}))
      ->capture_default_str();
  sub->add_option("--convention", o->convention, "opengl (glTF's; +Y up) or directx")
      ->check(CLI::IsMember(kNormalMapConventionNames.names()))
      ->capture_default_str();
  sub->add_flag("--report", o->report,
                "print how far a glTF renderer's normal is from the exact one (8 and 16 bits)");
  sub->add_option("-o,--output", o->output, "output file: .glb or .gltf")->required();
  return {sub, [o] { return run(*o); }};
}

}  // namespace wrinkle::cli
