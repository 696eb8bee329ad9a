// The `wrinkle` subcommands: each registers itself and its own options on the app, in a file
// of its own (apps/commands/<name>.cpp), and returns what runs it after a successful parse.
// Its own names live in namespace <name>_command: the CLI is compiled as one unit (unity build).
#pragma once

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "wrinkle/texture/atlas_bake.hpp"
#include "wrinkle/texture/image.hpp"

namespace wrinkle::cli {

struct Command {
  CLI::App* app;             ///< the subcommand, for "was it given?"
  std::function<int()> run;  ///< runs it with the parsed options; the exit status
};

Command add_eval(CLI::App& app);        // eval.cpp
Command add_accuracy(CLI::App& app);    // accuracy.cpp
Command add_tessellate(CLI::App& app);  // tessellate.cpp
Command add_bake(CLI::App& app);        // bake.cpp
Command add_composite(CLI::App& app);   // composite.cpp
Command add_average(CLI::App& app);     // average.cpp
Command add_render(CLI::App& app);      // render.cpp
Command add_export(CLI::App& app);      // export.cpp

/// Help for the options that take a spec.
inline constexpr const char* kSurfaceHelp =
    "surface spec: JSON text, or @file.json (its relative paths read beside the file)";
inline constexpr const char* kBumpHelp =
    "displacement spec: JSON text, or @file.json (its relative paths read beside the file)";

/// A file's extension with its dot, in lower case (".glb").
inline std::string lower_extension(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// Warns on stderr when a bake has texels in a nearly singular frame (AtlasBake::singular).
inline void warn_singular(const AtlasBake& bake, int resolution) {
  if (bake.singular == 0) return;
  std::fprintf(stderr,
               "wrinkle: warning: %zu of %zu texels lie where the mesh's interpolated frame is "
               "nearly singular (|det [T B N]| < %g: a degenerate mesh at --resolution %d); an "
               "engine cannot decode the map there; raise --resolution\n",
               bake.singular, bake.covered, kSingularFrame, resolution);
}

/// Writes `img` as PNG of `png_bits` when `path` ends in .png, else by write_image (EXR).
inline void write_output_image(const std::string& path, const Image& img, int png_bits) {
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".png") == 0)
    write_png(path, img, png_bits);
  else
    write_image(path, img);
}

}  // namespace wrinkle::cli
