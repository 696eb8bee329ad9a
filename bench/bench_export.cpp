// Export speed (issue 18's goal: a 512 × 512-per-face subdivision model with a 4096² map in
// ≤ 10 s on 2 cores): what `wrinkle export` does, stage by stage, on the Catmull–Clark cube of
// tests/data with a waves bump. Each stage is a counter in seconds per export; the whole is the
// iteration time. Args: cells a face side, map size, threads (one run compares 1 and 2).
//
//   build/release/bench/bench_export
//   build/release/bench/bench_export --benchmark_filter='/512/4096/'    (the goal, ~8 s each)
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <benchmark/benchmark.h>
#include <unistd.h>

#include "wrinkle/wrinkle.hpp"

namespace {

using namespace wrinkle;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void BM_export(benchmark::State& state) {
  const SurfaceSet surface = make_surface_set(std::string(R"({"type":"subdivision","mesh":")") +
                                              WRINKLE_BENCH_CUBE + "\"}");
  const DisplacementPtr bump =
      make_displacement(R"({"type":"waves","amplitude":0.01,"fu":8,"fv":8})");
  const int threads = static_cast<int>(state.range(2));
  set_default_threads(threads);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("wrinkle-bench-export-" + std::to_string(::getpid()) + ".glb"))
                               .string();
  double tess = 0, mikk = 0, bake = 0, write = 0;
  std::size_t triangles = 0;
  for (auto _ : state) {
    auto t = Clock::now();
    TessellateOptions o;
    o.resolution = static_cast<int>(state.range(0));
    o.atlas.size = static_cast<int>(state.range(1));
    Tessellation mesh = tessellate(surface, o);
    tess += since(t), t = Clock::now();
    mesh.mesh.corner_tangents = mikktspace_tangents(mesh.mesh);
    mikk += since(t), t = Clock::now();
    AtlasBakeOptions b;
    b.size = o.atlas.size;
    AtlasBake map = bake_atlas(surface, bump, mesh, b);
    bake += since(t), t = Clock::now();
    GltfExport out;
    out.mesh = std::move(mesh.mesh);
    out.normal_map = std::move(map.map);
    write_gltf(path, out);
    write += since(t);
    triangles = out.mesh.triangles.size();
  }
  std::filesystem::remove(path);
  set_default_threads(0);
  const auto n = static_cast<double>(state.iterations());
  state.counters["tessellate_s"] = tess / n;
  state.counters["mikktspace_s"] = mikk / n;
  state.counters["bake_s"] = bake / n;
  state.counters["write_s"] = write / n;
  state.counters["triangles"] = static_cast<double>(triangles);
}

BENCHMARK(BM_export)
    ->ArgNames({"cells", "map", "threads"})
    ->Args({128, 1024, 1})
    ->Args({128, 1024, 2})
    ->Args({512, 4096, 1})
    ->Args({512, 4096, 2})
    ->Iterations(1)
    ->Repetitions(3)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
