// wrinkle render SCENE.json|MODEL.glb|MODEL.obj -o out.png [--width W] [--height H] [--threads T]
//                [--samples N] [--supersample K]
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include <unistd.h>

#include "command.hpp"
#include "wrinkle/wrinkle.hpp"

namespace wrinkle::cli {

namespace render_command {

struct Options {
  std::string scene, output;
  int width = 0, height = 0, threads = 0, samples = 0, supersample = 0;
};

// A progress bar on stderr, shown once a render has taken more than a second
// (WRINKLE_PROGRESS_AFTER=seconds changes the delay; 0 shows it always). When stderr is not a
// terminal (a log file, a pipe, CI) the bar would be a flood of carriage returns: it prints
// one line at the end instead.
class ProgressBar {
 public:
  ProgressBar() : terminal_(isatty(fileno(stderr)) == 1) {
    if (const char* e = std::getenv("WRINKLE_PROGRESS_AFTER")) {
      char* end = nullptr;
      const double d = std::strtod(e, &end);
      if (end != e && d >= 0) delay_ = d;
    }
  }
  void operator()(double fraction) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const int percent = static_cast<int>(fraction * 100);
    if (s < delay_ || percent == last_) return;
    last_ = percent;
    if (!terminal_) return;
    draw(percent);
    if (percent == 100) std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  void finish() {
    if (last_ < 0) return;  // never shown: a quick render
    if (!terminal_) {
      draw(last_);
      std::fputc('\n', stderr);
    } else if (last_ != 100) {
      std::fputc('\n', stderr);
    }
  }

 private:
  void draw(int percent) const {
    const int filled = percent * 40 / 100;
    std::fprintf(stderr, "%swrinkle: rendering [%.*s%*s] %3d%%", terminal_ ? "\r" : "", filled,
                 "########################################", 40 - filled, "", percent);
  }

  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  bool terminal_;
  double delay_ = 1.0;
  int last_ = -1;
};

int run(const Options& o) {
  const std::string ext = o.scene.empty() || o.scene[0] == '{' ? "" : lower_extension(o.scene);
  const bool gltf = ext == ".gltf" || ext == ".glb";
  Scene scene = gltf ? make_gltf_scene(o.scene)
                : ext == ".obj"
                    ? make_obj_scene(o.scene)
                    : make_scene(read_spec_argument(
                          o.scene.empty() || o.scene[0] == '{' ? o.scene : "@" + o.scene));
  for (const std::string& note : scene.notes)
    std::fprintf(stderr, "wrinkle: note: %s\n", note.c_str());
  if (gltf && o.height > 0 && o.width == 0)  // keep the camera's aspect ratio
    scene.settings.width =
        std::clamp(static_cast<int>(std::lround(static_cast<double>(o.height) *
                                                scene.settings.width / scene.settings.height)),
                   1, 16384);
  if (o.width > 0) scene.settings.width = o.width;
  if (o.height > 0) scene.settings.height = o.height;
  if (o.threads > 0) scene.settings.threads = o.threads;
  if (o.samples > 0) scene.settings.samples = o.samples;
  if (o.supersample > 0) scene.settings.supersample = o.supersample, scene.settings.samples = 1;
  const auto t0 = std::chrono::steady_clock::now();
  auto bar = std::make_shared<ProgressBar>();
  scene.settings.progress = [bar](double f) { (*bar)(f); };
  // An RGBA8 target written as PNG goes from the framebuffer's bytes to the file as they are;
  // through an Image they would become floats (33 MB at 1080p) and be quantized back.
  const bool bytes =
      lower_extension(o.output) == ".png" && scene.settings.target == RenderTarget::rgba8;
  Image img;
  Rgba8Image rgba8;
  if (bytes)
    rgba8 = render_rgba8(scene.world, scene.view, scene.projection(), scene.settings);
  else
    img = render(scene);
  bar->finish();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (bytes)
    write_png(o.output, rgba8.data, rgba8.width, rgba8.height);
  else
    write_image(o.output, img);
  std::fprintf(stderr, "wrinkle: rendered %s: %d x %d in %.0f ms\n", o.output.c_str(),
               bytes ? rgba8.width : img.width(), bytes ? rgba8.height : img.height(), ms);
  return 0;
}

}  // namespace render_command

Command add_render(CLI::App& app) {
  using namespace render_command;
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "render", "Render a JSON scene (camera, lights, objects) or a glTF file to PNG or EXR");
  sub->add_option("scene", o->scene,
                  "scene file (JSON; its relative paths are read beside it), JSON text "
                  "starting with '{' (paths from the working directory), or a .gltf/.glb or .obj "
                  "file (its own camera, else one framing it; its lights, else a default light)")
      ->required();
  sub->add_option("--width", o->width, "override the scene's width")->check(CLI::Range(1, 16384));
  sub->add_option("--height", o->height, "override the scene's height")
      ->check(CLI::Range(1, 16384));
  sub->add_option("-o,--output", o->output, "output image (.png or .exr)")->required();
  sub->add_option("--threads", o->threads,
                  "worker threads (default: the scene's setting, else all cores)")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--samples", o->samples,
                  "MSAA samples per pixel, as GL: 1, 2, 4 or 8 (default: the scene's setting)")
      ->check(CLI::IsMember({1, 2, 4, 8}));
  sub->add_option("--supersample", o->supersample,
                  "render the K x K supersampled reference instead (1-64; replaces --samples)")
      ->check(CLI::Range(1, 64));
  return {sub, [o] { return run(*o); }};
}

}  // namespace wrinkle::cli
