// The `wrinkle` command line: evaluate displaced surfaces and measure first-order accuracy.
//
//   wrinkle eval --surface SPEC --bump SPEC [--method M] [--input FILE]
//   wrinkle accuracy --surface SPEC --bump SPEC [--grid N] [--json report.json]
//   wrinkle tessellate --surface SPEC [--bump SPEC] [--displace] --resolution N -o out.obj|ply
//   wrinkle bake --surface SPEC --bump SPEC --size N [--bits 8|16] [--convention opengl|directx]
//                [--method exact|first-order] -o map.png
//   wrinkle composite --src A.png --dst B.png --func SRC,DST[,SRC_ALPHA,DST_ALPHA]
//                     --equation EQ[,EQ_ALPHA] [--constant r,g,b,a] -o OUT.png
//   wrinkle render SCENE.json -o out.png [--width W] [--height H] [--threads T]
//
// SPEC is JSON text or @file.json. Errors go to stderr with a non-zero exit status.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "point_input.hpp"
#include "wrinkle/wrinkle.hpp"

namespace {

using namespace wrinkle;
using cli::InputPoints;
using cli::read_points;

void print_row(std::FILE* out, const Vec3& a, const Vec3& b) {
  std::fprintf(out, "%.17g %.17g %.17g %.17g %.17g %.17g\n", a.x(), a.y(), a.z(), b.x(), b.y(),
               b.z());
}

int run_eval(const std::string& surface_arg, const std::string& bump_arg,
             const std::string& method_name, const std::string& input) {
  const SurfaceSet surface = make_surface_set(read_spec_argument(surface_arg));
  const DisplacementPtr bump = make_displacement(read_spec_argument(bump_arg));
  const NormalMethod method = parse_normal_method(method_name);
  const bool with_face = surface.subdivision != nullptr;
  InputPoints pts;
  if (input.empty() || input == "-") {
    pts = read_points(std::cin, "<stdin>", with_face);
  } else {
    std::ifstream f(input);
    if (!f) throw Error("cannot open input file '" + input + "'");
    pts = read_points(f, input, with_face);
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

int run_accuracy(const std::string& surface_arg, const std::string& bump_arg, int grid,
                 const std::string& json) {
  const SurfaceSet surface = make_surface_set(read_spec_argument(surface_arg));
  const DisplacementPtr bump = make_displacement(read_spec_argument(bump_arg));
  const AccuracyReport r = accuracy_study(surface, bump, grid);
  if (!json.empty()) write_file(json, accuracy_report_json(r));  // first: a failure prints nothing
  std::printf("surface %s (%d face%s), bump %s, %d x %d grid per face (%zu points)\n",
              surface.subdivision ? "subdivision" : surface.faces[0]->type().c_str(),
              surface.face_count(), surface.face_count() == 1 ? "" : "s", bump->type().c_str(),
              grid, grid, r.points);
  std::printf("%-34s %14s %14s %12s %12s\n", "angle", "max [rad]", "median [rad]", "max [deg]",
              "median [deg]");
  const auto row = [](const char* name, const AngleStats& s) {
    std::printf("%-34s %14.6e %14.6e %12.6g %12.6g\n", name, s.max, s.median, degrees(s.max),
                degrees(s.median));
  };
  row("first-order vs exact (error)", r.first_order_error);
  row("error bound", r.error_bound);
  row("n vs exact (perturbation)", r.perturbation);
  row("course formula vs exact", r.course_error);
  std::printf("bound >= error at every point: %s (%zu violations); max bound/error %.6f\n",
              r.bound_violations == 0 ? "yes" : "NO", r.bound_violations, r.max_bound_ratio);
  std::printf(
      "log-log slope of max error vs amplitude scale eps in [1e-4, 1e-1]: first-order %.4f, "
      "course formula %.4f\n",
      r.slope, r.course_slope);
  return 0;
}

int run_tessellate(const std::string& surface_arg, const std::string& bump_arg, bool displace,
                   const std::string& method_name, int resolution, const std::string& output) {
  const SurfaceSet surface = make_surface_set(read_spec_argument(surface_arg));
  TessellateOptions o;
  o.resolution = resolution;
  o.displace = displace;
  o.method = parse_normal_method(method_name);
  if (!bump_arg.empty()) o.bump = make_displacement(read_spec_argument(bump_arg));
  if (displace && !o.bump) throw Error("--displace needs --bump");
  // The file is checked against the memory budget before the mesh is computed, not after.
  const TessellationSize n = tessellation_size(surface, o);
  check_memory(mesh_file_bytes(output, n.vertices, n.triangles, true, true),
               output + ": a mesh file of " + std::to_string(n.vertices) + " vertices and " +
                   std::to_string(n.triangles) + " triangles (--resolution " +
                   std::to_string(resolution) + ")");
  const Tessellation t = tessellate(surface, o);
  write_triangle_mesh(output, t.mesh);
  std::fprintf(stderr, "wrinkle: wrote %s: %zu vertices, %zu triangles\n", output.c_str(),
               t.mesh.positions.size(), t.mesh.triangles.size());
  return 0;
}

int run_bake(const std::string& surface_arg, const std::string& bump_arg, int size, int bits,
             const std::string& convention, const std::string& method, const std::string& output) {
  const SurfaceSet surface = make_surface_set(read_spec_argument(surface_arg));
  if (surface.face_count() != 1)
    throw Error("bake: the surface has " + std::to_string(surface.face_count()) +
                " faces; normal maps are baked over a one-face surface's (u, v) domain");
  const DisplacementPtr bump =
      surface.bump_for_face(make_displacement(read_spec_argument(bump_arg)), 0);
  BakeOptions o;
  o.width = o.height = size;
  o.method = parse_normal_method(method);
  o.convention =
      convention == "directx" ? NormalMapConvention::directx : NormalMapConvention::opengl;
  write_png(output, bake_normal_map(surface.face(0), bump, o), bits);
  std::fprintf(stderr, "wrinkle: wrote %s: %d x %d, %d-bit, %s convention\n", output.c_str(), size,
               size, bits, convention.c_str());
  return 0;
}

int run_composite(const std::string& src_path, const std::string& dst_path, const std::string& func,
                  const std::string& equation, const std::string& constant,
                  const std::string& output) {
  BlendState st;
  try {
    parse_blend_func(func, st);
  } catch (const ArgumentError& e) {
    throw Error(std::string("--func: ") + e.what());
  }
  try {
    parse_blend_equations(equation, st);
  } catch (const ArgumentError& e) {
    throw Error(std::string("--equation: ") + e.what());
  }
  try {
    if (!constant.empty()) parse_blend_constant(constant, st);
  } catch (const ArgumentError& e) {
    throw Error(std::string("--constant: ") + e.what());
  }
  ImageInfo si, di;
  const Image src = read_image(src_path, &si), dst = read_image(dst_path, &di);
  if (src.width() != dst.width() || src.height() != dst.height())
    throw Error("composite: " + src_path + " is " + std::to_string(src.width()) + " x " +
                std::to_string(src.height()) + " but " + dst_path + " is " +
                std::to_string(dst.width()) + " x " + std::to_string(dst.height()));
  const bool eight_bit = si.bits == 8 && di.bits == 8;
  Image out(src.width(), src.height(), 4);
  for (int y = 0; y < src.height(); ++y)
    for (int x = 0; x < src.width(); ++x) {
      const Eigen::Vector4d s = src.texel(x, y), d = dst.texel(x, y);
      Eigen::Vector4d r;
      if (eight_bit) {
        Rgba8 s8, d8;
        for (int c = 0; c < 4; ++c)
          s8[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(s[c] * 255)),
          d8[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(d[c] * 255));
        const Rgba8 b = blend8(st, s8, d8);
        for (int c = 0; c < 4; ++c) r[c] = b[static_cast<std::size_t>(c)] / 255.0;
      } else {
        r = blend(st, s, d);
      }
      for (int c = 0; c < 4; ++c) out.at(x, y, c) = static_cast<float>(r[c]);
    }
  if (output.size() >= 4 && output.substr(output.size() - 4) == ".png")
    write_png(output, out, eight_bit ? 8 : 16);
  else
    write_image(output, out);
  return 0;
}

// The mean of n equal-sized images, each weighted 1/n (GL's 8-bit arithmetic when all are 8-bit PNGs).
int run_average(const std::vector<std::string>& inputs, const std::string& output) {
  if (inputs.size() < 2) throw Error("average: give at least two images");
  std::vector<Image> images;
  bool eight_bit = true;
  for (const std::string& p : inputs) {
    ImageInfo info;
    images.push_back(read_image(p, &info));
    eight_bit = eight_bit && info.bits == 8;
    if (images.back().width() != images[0].width() || images.back().height() != images[0].height())
      throw Error("average: " + p + " is " + std::to_string(images.back().width()) + " x " +
                  std::to_string(images.back().height()) + " but " + inputs[0] + " is " +
                  std::to_string(images[0].width()) + " x " + std::to_string(images[0].height()));
  }
  const int W = images[0].width(), H = images[0].height();
  Image out(W, H, 4);
  std::vector<Rgba8> px8(images.size());
  std::vector<Eigen::Vector4d> px(images.size());
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      Eigen::Vector4d r;
      for (std::size_t i = 0; i < images.size(); ++i) {
        px[i] = images[i].texel(x, y);
        for (int c = 0; c < 4; ++c)
          px8[i][static_cast<std::size_t>(c)] =
              static_cast<std::uint8_t>(std::lround(px[i][c] * 255));
      }
      if (eight_bit) {
        const Rgba8 b = blend_average8(px8);
        for (int c = 0; c < 4; ++c) r[c] = b[static_cast<std::size_t>(c)] / 255.0;
      } else {
        r = blend_average(px);
      }
      for (int c = 0; c < 4; ++c) out.at(x, y, c) = static_cast<float>(r[c]);
    }
  if (output.size() >= 4 && output.substr(output.size() - 4) == ".png")
    write_png(output, out, eight_bit ? 8 : 16);
  else
    write_image(output, out);
  std::fprintf(stderr, "wrinkle: averaged %zu images into %s (%s)\n", images.size(), output.c_str(),
               eight_bit ? "GL 8-bit arithmetic" : "exact");
  return 0;
}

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

int run_render(const std::string& scene_arg, int width, int height, int threads,
               const std::string& output) {
  Scene scene = make_scene(
      read_spec_argument(scene_arg.empty() || scene_arg[0] == '{' ? scene_arg : "@" + scene_arg));
  if (width > 0) scene.settings.width = width;
  if (height > 0) scene.settings.height = height;
  if (threads > 0) scene.settings.threads = threads;
  const auto t0 = std::chrono::steady_clock::now();
  auto bar = std::make_shared<ProgressBar>();
  scene.settings.progress = [bar](double f) { (*bar)(f); };
  const Image img = render(scene);
  bar->finish();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  write_image(output, img);
  std::fprintf(stderr, "wrinkle: rendered %s: %d x %d in %.0f ms\n", output.c_str(), img.width(),
               img.height(), ms);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wrinkle: exact and first-order normals of bump-mapped surfaces"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "wrinkle 0.1.0");

  std::string surface, bump, method = "exact", input, accuracy_json;
  int grid = 64;

  CLI::App* eval = app.add_subcommand(
      "eval",
      "Displaced points and normals: reads lines \"u v\" (\"face u v\" on subdivision surfaces), "
      "prints \"x y z nx ny nz\" (%.17g)");
  eval->add_option(
          "--surface", surface,
          "surface spec: JSON text, or @file.json (its relative paths read beside the file)")
      ->required();
  eval->add_option(
          "--bump", bump,
          "displacement spec: JSON text, or @file.json (its relative paths read beside the file)")
      ->required();
  eval->add_option("--method", method,
                   "exact | first-order | surface-gradient | finite-difference | none")
      ->check(CLI::IsMember({"exact", "first-order", "surface-gradient", "finite-difference",
                             "none", "course-printed"}))
      ->capture_default_str();
  eval->add_option("--input", input, "file of \"u v\" lines (default: standard input)");

  CLI::App* acc = app.add_subcommand(
      "accuracy",
      "Angles between first-order and exact normals over a grid on every face, the error bound, "
      "and the convergence slope");
  acc->add_option(
         "--surface", surface,
         "surface spec: JSON text, or @file.json (its relative paths read beside the file)")
      ->required();
  acc->add_option(
         "--bump", bump,
         "displacement spec: JSON text, or @file.json (its relative paths read beside the file)")
      ->required();
  acc->add_option("--grid", grid, "grid points per side")
      ->check(CLI::Range(2, 4096))
      ->capture_default_str();
  acc->add_option("--json", accuracy_json, "also write the report as JSON to this file");

  std::string output;
  bool displace = false;
  int resolution = 16;
  std::string tess_bump, tess_method = "exact";
  CLI::App* tess = app.add_subcommand(
      "tessellate",
      "Triangle mesh of a surface (optionally displaced), uniform per face, written as OBJ or PLY");
  tess->add_option(
          "--surface", surface,
          "surface spec: JSON text, or @file.json (its relative paths read beside the file)")
      ->required();
  tess->add_option("--bump", tess_bump,
                   "displacement spec: JSON text or @file.json (normals follow --method)");
  tess->add_flag("--displace", displace, "move the vertices to p + d n");
  tess->add_option("--method", tess_method,
                   "normals: exact | first-order | surface-gradient | finite-difference | none")
      ->check(
          CLI::IsMember({"exact", "first-order", "surface-gradient", "finite-difference", "none"}))
      ->capture_default_str();
  tess->add_option("--resolution", resolution,
                   "grid cells per face side (the file is checked against WRINKLE_MEMORY_BUDGET "
                   "before it is computed)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  tess->add_option("-o,--output", output, "output file: .obj or .ply")->required();

  int size = 256, bits = 8;
  std::string convention = "opengl", bake_method = "first-order";
  CLI::App* bake = app.add_subcommand(
      "bake", "Bake the tangent-space normal map of a displacement over a surface (PNG)");
  bake->add_option("--surface", surface, "surface spec (one face): JSON text or @file.json")
      ->required();
  bake->add_option(
          "--bump", bump,
          "displacement spec: JSON text, or @file.json (its relative paths read beside the file)")
      ->required();
  bake->add_option("--size", size, "map width and height in texels")
      ->check(CLI::Range(1, 16384))
      ->capture_default_str();
  bake->add_option("--bits", bits, "bits per channel")
      ->check(CLI::IsMember({8, 16}))
      ->capture_default_str();
  bake->add_option("--convention", convention, "opengl (+Y up) or directx (green flipped)")
      ->check(CLI::IsMember({"opengl", "directx"}))
      ->capture_default_str();
  bake->add_option("--method", bake_method, "exact | first-order")
      ->check(CLI::IsMember({"exact", "first-order"}))
      ->capture_default_str();
  bake->add_option("-o,--output", output, "output PNG")->required();

  std::string comp_src, comp_dst, comp_func, comp_eq = "ADD", comp_constant;
  CLI::App* comp = app.add_subcommand("composite",
                                      "Blend two equal-sized images with one OpenGL blend state "
                                      "(8-bit PNGs use GL's 8-bit arithmetic)");
  comp->add_option("--src", comp_src, "source image (PNG or EXR)")->required();
  comp->add_option("--dst", comp_dst, "destination image (PNG or EXR)")->required();
  comp->add_option("--func", comp_func,
                   "SRC,DST[,SRC_ALPHA,DST_ALPHA], GL factor names without GL_")
      ->required();
  comp->add_option("--equation", comp_eq,
                   "EQ[,EQ_ALPHA]: ADD, SUBTRACT, REVERSE_SUBTRACT, MIN, MAX")
      ->capture_default_str();
  comp->add_option("--constant", comp_constant, "blend constant r,g,b,a");
  comp->add_option("-o,--output", output,
                   "output image (PNG: 8-bit for 8-bit inputs, else 16-bit; or EXR)")
      ->required();

  std::vector<std::string> avg_inputs;
  CLI::App* avg = app.add_subcommand("average",
                                     "Blend n equal-sized images, each weighted 1/n "
                                     "(CONSTANT_ALPHA, ONE; 8-bit PNGs use GL's 8-bit arithmetic)");
  avg->add_option("images", avg_inputs, "input images (PNG or EXR), two or more")->required();
  avg->add_option("-o,--output", output, "output image (.png or .exr)")->required();

  std::string scene_file;
  int render_width = 0, render_height = 0;
  CLI::App* rend =
      app.add_subcommand("render", "Render a JSON scene (camera, lights, objects) to PNG or EXR");
  rend->add_option("scene", scene_file,
                   "scene file (JSON; its relative paths are read beside it), or JSON text "
                   "starting with '{' (paths from the working directory)")
      ->required();
  rend->add_option("--width", render_width, "override the scene's width")
      ->check(CLI::Range(1, 16384));
  rend->add_option("--height", render_height, "override the scene's height")
      ->check(CLI::Range(1, 16384));
  rend->add_option("-o,--output", output, "output image (.png or .exr)")->required();
  int render_threads = 0;
  rend->add_option("--threads", render_threads,
                   "worker threads (default: the scene's setting, else all cores)")
      ->check(CLI::Range(1, 1024));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*eval) return run_eval(surface, bump, method, input);
    if (*acc) return run_accuracy(surface, bump, grid, accuracy_json);
    if (*tess) return run_tessellate(surface, tess_bump, displace, tess_method, resolution, output);
    if (*bake) return run_bake(surface, bump, size, bits, convention, bake_method, output);
    if (*comp) return run_composite(comp_src, comp_dst, comp_func, comp_eq, comp_constant, output);
    if (*avg) return run_average(avg_inputs, output);
    if (*rend) return run_render(scene_file, render_width, render_height, render_threads, output);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wrinkle: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
