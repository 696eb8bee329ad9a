// Frame time of the benchmark scene bench/scenes/torus_bump.json (issue 6: torus R = 1,
// r = 0.4 as a 500 × 200 quad grid, waves bump a = 0.01, fu = fv = 20, first-order normal,
// Blinn-Phong, 1920 × 1080, RGBA8), rendered repeatedly: at 1 and 2 threads, split into the
// stages the renderer times (RenderStats), and scaled in resolution and triangle count.
//
//   build/release/bench/bench_render --benchmark_counters_tabular=true
#include <chrono>
#include <string>

#include <benchmark/benchmark.h>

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
