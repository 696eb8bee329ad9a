// wrinkle tessellate --surface SPEC [--bump SPEC] [--displace] --resolution N [--no-weld]
//                    [--tangents] -o out.obj|ply
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "wrinkle/wrinkle.hpp"

namespace wrinkle::cli {

namespace tessellate_command {

// Every normal method but the course's misprint.
std::vector<std::string> method_names() {
  std::vector<std::string> names = kNormalMethodNames.names();
  std::erase(names, std::string(to_string(NormalMethod::course_printed)));
  return names;
}

struct Options {
  std::string surface, bump, method = "exact", output;
  bool displace = false, no_weld = false, tangents = false;
  int resolution = 16;
};

int run(const Options& opt) {
  const SurfaceSet surface = make_surface_set(read_spec_argument(opt.surface));
  TessellateOptions o;
  o.resolution = opt.resolution;
  o.displace = opt.displace;
  o.method = parse_normal_method(opt.method);
  if (!opt.bump.empty()) o.bump = make_displacement(read_spec_argument(opt.bump));
  if (opt.displace && !o.bump) throw Error("--displace needs --bump");
  o.weld = !opt.no_weld;
  if (opt.tangents && lower_extension(opt.output) != ".ply")
    throw Error("--tangents needs a .ply output (OBJ has no place for tangents): " + opt.output);
  // The file is checked against the memory budget before the mesh is computed, not after.
  const TessellationSize n = tessellation_size(surface, o);
  check_memory(mesh_file_bytes(opt.output, n.vertices, n.triangles, true, true),
               opt.output + ": a mesh file of " + std::to_string(n.vertices) + " vertices and " +
                   std::to_string(n.triangles) + " triangles (--resolution " +
                   std::to_string(opt.resolution) + ")");
  Tessellation t = tessellate(surface, o);
  if (opt.tangents) t.mesh.corner_tangents = mikktspace_tangents(t.mesh);
  write_triangle_mesh(opt.output, t.mesh);
  std::fprintf(stderr, "wrinkle: wrote %s: %zu vertices, %zu triangles\n", opt.output.c_str(),
               t.mesh.positions.size(), t.mesh.triangles.size());
  return 0;
}

}  // namespace tessellate_command

Command add_tessellate(CLI::App& app) {
  using namespace tessellate_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "tessellate",
      "Triangle mesh of a surface (optionally displaced), uniform per face, written as OBJ or PLY");
  sub->add_option("--surface", o->surface, kSurfaceHelp)->required();
  sub->add_option("--bump", o->bump,
                  "displacement spec: JSON text or @file.json (normals follow --method)");
  sub->add_flag("--displace", o->displace, "move the vertices to p + d n");
  sub->add_option("--method", o->method,
                  "normals: exact | first-order | surface-gradient | finite-difference | none")
      ->check(CLI::IsMember(method_names()))
      ->capture_default_str();
  sub->add_option("--resolution", o->resolution,
                  "grid cells per face side (the file is checked against WRINKLE_MEMORY_BUDGET "
                  "before it is computed)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  sub->add_flag("--no-weld", o->no_weld,
                "give every face its own vertices (by default the vertices faces share are one, "
                "where normal and UV agree)");
  sub->add_flag("--tangents", o->tangents,
                "add MikkTSpace tangents (tx ty tz tw per vertex; .ply only)");
  sub->add_option("-o,--output", o->output, "output file: .obj or .ply")->required();
  return {sub, [o] { return run(*o); }};
}

}  // namespace wrinkle::cli
