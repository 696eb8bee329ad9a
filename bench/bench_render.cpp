// Frame time of the benchmark scene bench/scenes/torus_bump.json (issue 6: torus R = 1,
// r = 0.4 as a 500 × 200 quad grid, waves bump a = 0.01, fu = fv = 20, first-order normal,
// Blinn-Phong, 1920 × 1080, RGBA8), rendered repeatedly: at 1 and 2 threads, split into the
// stages the renderer times (RenderStats), and scaled in resolution and triangle count.
//
//   build/release/bench/bench_render --benchmark_counters_tabular=true
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wrinkle/wrinkle.hpp"

#ifndef WRINKLE_BENCH_SCENE
#error "WRINKLE_BENCH_SCENE must name bench/scenes/torus_bump.json"
#endif

namespace {

using namespace wrinkle;

const Scene& scene() {
  static const Scene s = make_scene(read_spec_argument(std::string("@") + WRINKLE_BENCH_SCENE));
  return s;
}

// args: threads, width, cells along u (v gets 2/5 of it, as in the scene), reuse a RenderCache (1) or not (0)
void BM_render(benchmark::State& state) {
  Scene s = scene();
  s.settings.threads = static_cast<int>(state.range(0));
  if (state.range(1) != 1920) {
    s.settings.width = static_cast<int>(state.range(1));
    s.settings.height = static_cast<int>(state.range(1) * 9 / 16);
  }
  s.world.objects[0].resolution = static_cast<int>(state.range(2));
  s.world.objects[0].resolution_v = static_cast<int>(state.range(2) * 2 / 5);
  RenderStats total, st;
  const World& w = s.world;
  RenderCache cache;  // an animation's steady state: buffers reused from frame to frame
  Rgba8Image img;
  const bool reuse = state.range(3) != 0;
  // The steady state: one untimed frame fills the cache (otherwise every run's first timed
  // frame was a fresh one: a sixth of the iterations at 4K).
  if (reuse) render_rgba8(w, s.view, s.projection(), s.settings, img, cache, &st);
  for (auto _ : state) {
    if (reuse)
      render_rgba8(w, s.view, s.projection(), s.settings, img, cache, &st);
    else
      img = render_rgba8(w, s.view, s.projection(), s.settings, &st);
    benchmark::DoNotOptimize(img.data.data());
    total.tessellate_ms += st.tessellate_ms, total.geometry_ms += st.geometry_ms;
    total.raster_shade_ms += st.raster_shade_ms;
    total.triangles = st.triangles, total.fragments_shaded = st.fragments_shaded;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["vertices_ms"] = total.tessellate_ms / n;
  state.counters["setup_bin_ms"] = total.geometry_ms / n;
  state.counters["raster_shade_ms"] = total.raster_shade_ms / n;
  state.counters["triangles"] =
      static_cast<double>(2 * s.world.objects[0].resolution * s.world.objects[0].resolution_v);
  state.counters["front_tris"] = static_cast<double>(total.triangles);
  state.counters["fragments"] = static_cast<double>(total.fragments_shaded);
}

// The same torus as a triangle mesh (issue 17: a mesh costs no more per fragment than an
// analytic surface): the scene's surface tessellated at the scene's resolution, with unit
// vertex normals and UVs = (u, v), so that the waves bump, looked up at the UVs, is the same
// field. Two more rows draw both with the waves baked into a 1024² normal map instead (an
// asset's usual bump), decoded on the mesh in its MikkTSpace frame. args: threads; analytic (0),
// mesh (1), normal-mapped mesh (2), normal-mapped analytic (3). Compare ns_per_fragment of 1
// with 0, and of 2 with 3.
void BM_render_mesh(benchmark::State& state) {
  Scene s = scene();
  s.settings.threads = static_cast<int>(state.range(0));
  RenderObject& ob = s.world.objects[0];
  const bool mesh = state.range(1) == 1 || state.range(1) == 2;
  DisplacementPtr map;
  if (state.range(1) >= 2) {
    BakeOptions bo;
    bo.width = bo.height = 1024;
    map = std::make_shared<NormalMapDisplacement>(
        std::make_shared<const Texture>(bake_normal_map(ob.surface.face(0), ob.bump, bo)),
        NormalMapConvention::opengl, NormalMapLookup{}, nullptr);
  }
  if (mesh) {
    TessellateOptions to;
    to.resolution = ob.resolution, to.resolution_v = ob.resolution_v;
    Tessellation t = tessellate(ob.surface, to);
    if (map) t.mesh.corner_tangents = mikktspace_tangents(t.mesh);
    ob.surface = mesh_surface_set(std::move(t.mesh), "torus mesh", true);
    ob.resolution = 1, ob.resolution_v = 0;
  }
  if (map) ob.bump = map;
  RenderStats st;
  RenderCache cache;
  Rgba8Image img;
  double vertices_ms = 0, setup_ms = 0, shade_ms = 0, frags = 0;
  for (auto _ : state) {
    render_rgba8(s.world, s.view, s.projection(), s.settings, img, cache, &st);
    benchmark::DoNotOptimize(img.data.data());
    vertices_ms += st.tessellate_ms, setup_ms += st.geometry_ms, shade_ms += st.raster_shade_ms;
    frags = static_cast<double>(st.fragments_shaded);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["vertices_ms"] = vertices_ms / n;
  state.counters["setup_bin_ms"] = setup_ms / n;
  state.counters["raster_shade_ms"] = shade_ms / n;
  state.counters["fragments"] = frags;
  state.counters["ns_per_fragment"] = shade_ms / n * 1e6 / frags;
}

// The sRGB framebuffer's cost (issue 19): the benchmark frame, warm, 2 threads, without and
// with framebuffer_srgb, in one run.
void BM_render_srgb(benchmark::State& state) {
  Scene s = scene();
  s.settings.threads = 2;
  s.settings.framebuffer_srgb = state.range(0) != 0;
  RenderCache cache;
  Rgba8Image img;
  for (auto _ : state) {
    render_rgba8(s.world, s.view, s.projection(), s.settings, img, cache, nullptr);
    benchmark::DoNotOptimize(img.data.data());
  }
}
BENCHMARK(BM_render_srgb)
    ->ArgName("srgb")
    ->Arg(0)
    ->Arg(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A frame and its baseline, rendered alternately and each timed (warm, 2 threads): the reported
// time is the frame's, `base_ms` the baseline's, and `vs_base` the ratio of their sums. This
// VM's speed drifts by up to ±30 % within a minute, so frames measured back to back, on the same
// machine state, give the ratio; a case against itself shows the noise left (about 1.00).
void paired(benchmark::State& state, const Scene& frame, const Scene& base) {
  RenderCache cache, base_cache;
  Rgba8Image img, base_img;
  // One frame of each first: the steady state of an animation, its buffers and shadow maps'
  // pages already mapped (six faces of 2048^2 floats for a point light are 100 MB).
  render_rgba8(frame.world, frame.view, frame.projection(), frame.settings, img, cache, nullptr);
  render_rgba8(base.world, base.view, base.projection(), base.settings, base_img, base_cache,
               nullptr);
  double t_frame = 0, t_base = 0;
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    render_rgba8(base.world, base.view, base.projection(), base.settings, base_img, base_cache,
                 nullptr);
    const auto t1 = Clock::now();
    render_rgba8(frame.world, frame.view, frame.projection(), frame.settings, img, cache, nullptr);
    const auto t2 = Clock::now();
    benchmark::DoNotOptimize(img.data.data());
    const double a = std::chrono::duration<double>(t1 - t0).count(),
                 b = std::chrono::duration<double>(t2 - t1).count();
    t_base += a, t_frame += b;
    state.SetIterationTime(b);
  }
  state.counters["base_ms"] = 1e3 * t_base / static_cast<double>(state.iterations());
  state.counters["vs_base"] = t_frame / t_base;
}

// Shadows' cost (issue 19: one light with a 2048^2 map within 1.5x of the frame without): the
// benchmark frame with its point light casting through a cube shadow map of 2048^2 faces (1)
// against the same light without (0), and as a directional light from the same side with a
// 2048^2 map (3) against it without (2).
Scene shadow_scene(int mode) {
  Scene s = scene();
  s.settings.threads = 2;
  s.world.lights[0].shadow = mode == 1 || mode == 3;
  if (mode >= 2) {
    s.world.lights[0].directional = true;
    s.world.lights[0].position = s.world.lights[0].position.normalized();
  }
  s.world.lights[0].shadow_map_size = 2048;
  return s;
}
void BM_render_shadow(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  paired(state, shadow_scene(mode), shadow_scene(mode & 2));
}
BENCHMARK(BM_render_shadow)
    ->ArgName("light")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3)
    ->UseManualTime();

// Specular anti-aliasing's cost (issue 19: footprint within 1.3x of the frame without): the
// benchmark frame with its material's specular_aa none (0), toksvig (1) and footprint (2), each
// against none.
Scene specular_scene(int aa) {
  Scene s = scene();
  s.settings.threads = 2;
  s.world.objects[0].material.specular_aa = static_cast<SpecularAA>(aa);
  return s;
}
void BM_render_specular_aa(benchmark::State& state) {
  paired(state, specular_scene(static_cast<int>(state.range(0))), specular_scene(0));
}
BENCHMARK(BM_render_specular_aa)
    ->ArgName("aa")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3)
    ->UseManualTime();

// MSAA's cost (issue 19: 4x within 1.5x of the 1x frame): samples 1, 2, 4 and 8, each
// against 1.
Scene msaa_scene(int samples) {
  Scene s = scene();
  s.settings.threads = 2;
  s.settings.samples = samples;
  return s;
}
void BM_render_msaa(benchmark::State& state) {
  paired(state, msaa_scene(static_cast<int>(state.range(0))), msaa_scene(1));
}
BENCHMARK(BM_render_msaa)
    ->ArgName("samples")
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3)
    ->UseManualTime();

// --- Whole processes (issue 20) ---------------------------------------------------------

// Runs argv[0] with argv, stdout to /dev/null and stderr to `log`; returns its wall time in ms
// (start to exit), or a negative value if it could not start or failed.
double run_process(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int err = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  if (err != 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return -1;
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Each iteration, in turn: the whole `wrinkle render` process for the scene, PNG written
// (--threads 2); Mesa llvmpipe's whole process for the same scene and its PNG, through the same
// PNG writer (tests/gl/gl_agreement --render: the library's tessellation and vertices, the
// shading in GLSL, LLVM's JIT included; llvmpipe's own threads, one per core); and one warm
// frame in this process (2 threads, a RenderCache). Counters: both processes' wall times and
// their ratio (goal ≤ 0.5), the render time the CLI reports for its fresh process, and that
// against the warm frame (goal ≤ 1.5), as means and as the median fresh render (one slow run
// moves a mean of fresh processes a lot; see BM_process_idle). The manual time is the wrinkle
// process's.
//
// BM_process_idle waits `idle` seconds before each process. Where a virtual machine's host
// takes back the memory its guest frees (this one's does: virtio-balloon free page reporting,
// in 2 MiB blocks, about 2 s after they are freed), a transparent huge page made after a pause
// costs 3.5-4.4 ms, against 0.09 ms for one freed a moment ago; 4 KiB pages cost the same
// either way (1.2-1.7 µs each, by the day). The library's buffers are in 4 KiB pages. Yet the
// rows do not always agree: the fresh render after idle took 31.2 against 32.5 ms back to back
// in one sitting of 2026-12-24, 43 against 38.7 ms in another.
void process_runs(benchmark::State& state, int idle) {
  const std::string cli = WRINKLE_BENCH_CLI, mesa = WRINKLE_BENCH_MESA;
  if (cli.empty()) {
    state.SkipWithError("the CLI was not built (WRINKLE_BUILD_APPS=OFF)");
    return;
  }
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(::getpid());
  const std::string png = (dir / ("wrinkle-bench-process-" + tag + ".png")).string();
  const std::string log = (dir / ("wrinkle-bench-process-" + tag + ".log")).string();
  Scene s = scene();
  s.settings.threads = 2;
  RenderCache cache;
  Rgba8Image img;
  for (int k = 0; k < 3; ++k) render_rgba8(s.world, s.view, s.projection(), s.settings, img, cache);
  double ours = 0, theirs = 0, warm = 0;
  std::vector<double> fresh;
  int mesa_runs = 0;
  for (auto _ : state) {
    if (idle > 0) ::sleep(static_cast<unsigned>(idle));
    const double t =
        run_process({cli, "render", WRINKLE_BENCH_SCENE, "-o", png, "--threads", "2"}, log);
    if (t < 0) {
      state.SkipWithError("wrinkle render failed");
      break;
    }
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    std::smatch m;
    const std::string said = text.str();
    if (!std::regex_search(said, m, std::regex(R"(in ([0-9.]+) ms)"))) {
      state.SkipWithError("wrinkle render did not report its time");
      break;
    }
    state.SetIterationTime(t / 1000);
    ours += t;
    fresh.push_back(std::stod(m[1]));
    if (!mesa.empty()) {
      if (idle > 0) ::sleep(static_cast<unsigned>(idle));
      const double g = run_process({mesa, WRINKLE_BENCH_SCENE, "--render", png}, log);
      if (g > 0) theirs += g, ++mesa_runs;
    }
    const auto t0 = std::chrono::steady_clock::now();
    render_rgba8(s.world, s.view, s.projection(), s.settings, img, cache);
    warm +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  std::remove(png.c_str());
  std::remove(log.c_str());
  if (fresh.empty()) return;
  const double n = static_cast<double>(fresh.size());
  state.counters["wrinkle_ms"] = ours / n;
  if (mesa_runs > 0) {
    state.counters["mesa_ms"] = theirs / mesa_runs;
    state.counters["wrinkle/mesa"] = (ours / n) / (theirs / mesa_runs);
  }
  double sum = 0;
  for (double f : fresh) sum += f;
  std::sort(fresh.begin(), fresh.end());
  const std::size_t h = fresh.size() / 2;
  const double median = fresh.size() % 2 ? fresh[h] : 0.5 * (fresh[h - 1] + fresh[h]);
  state.counters["fresh_render_ms"] = sum / n;
  state.counters["fresh_median_ms"] = median;
  state.counters["warm_ms"] = warm / n;
  state.counters["fresh/warm"] = sum / warm;
  state.counters["median/warm"] = median / (warm / n);
}
void BM_process(benchmark::State& state) { process_runs(state, 0); }
BENCHMARK(BM_process)->Unit(benchmark::kMillisecond)->MinTime(5)->UseManualTime();
void BM_process_idle(benchmark::State& state) {
  process_runs(state, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_process_idle)
    ->ArgName("idle_s")
    ->Arg(3)
    ->Iterations(6)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();

}  // namespace

BENCHMARK(BM_render_mesh)
    ->Args({2, 0})
    ->Args({2, 1})
    ->Args({2, 2})
    ->Args({2, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The benchmark scene itself, at 1 and 2 threads, as repeated frames (cache) and as one-off renders.
BENCHMARK(BM_render)
    ->Args({1, 1920, 500, 1})
    ->Args({2, 1920, 500, 1})
    ->Args({1, 1920, 500, 0})
    ->Args({2, 1920, 500, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Resolution scaling (2 threads, 200,000 triangles).
BENCHMARK(BM_render)
    ->Args({2, 480, 500, 1})
    ->Args({2, 960, 500, 1})
    ->Args({2, 3840, 500, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Triangle-count scaling (2 threads, 1920 × 1080): 8,000 … 800,000 triangles.
BENCHMARK(BM_render)
    ->Args({2, 1920, 100, 1})
    ->Args({2, 1920, 250, 1})
    ->Args({2, 1920, 1000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
