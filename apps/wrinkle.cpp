// The `wrinkle` command line: evaluate displaced surfaces and measure first-order accuracy.
//
//   wrinkle eval --surface SPEC --bump SPEC [--method M] [--input FILE]
//   wrinkle accuracy --surface SPEC --bump SPEC [--grid N] [--json report.json]
//   wrinkle tessellate --surface SPEC [--bump SPEC] [--displace] --resolution N -o out.obj|ply
//   wrinkle bake --surface SPEC --bump SPEC --size N [--bits 8|16] [--convention opengl|directx]
//                [--method exact|first-order] -o map.png
//   wrinkle composite --src A.png --dst B.png --func SRC,DST[,SRC_ALPHA,DST_ALPHA]
//                     --equation EQ[,EQ_ALPHA] [--constant r,g,b,a] -o OUT.png
//   wrinkle average A.png B.png [C.png …] -o OUT.png
//   wrinkle render SCENE.json -o out.png [--width W] [--height H] [--threads T]
//
// SPEC is JSON text or @file.json. Errors go to stderr with a non-zero exit status. Each
// subcommand, with its options, is a file of apps/commands/.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands/command.hpp"
#include "wrinkle/core/limits.hpp"
#include "wrinkle/core/version.hpp"

int main(int argc, char** argv) {
  using namespace wrinkle::cli;
  // One job, then exit: what one stage frees, the next reuses without faulting it in again.
  wrinkle::use_retaining_heap();
  CLI::App app{"wrinkle: exact and first-order normals of bump-mapped surfaces"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("wrinkle ") + wrinkle::version());
  const std::vector<Command> commands = {add_eval(app),   add_accuracy(app),  add_tessellate(app),
                                         add_bake(app),   add_composite(app), add_average(app),
                                         add_render(app), add_export(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const Command& c : commands)
      if (*c.app) return c.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wrinkle: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
