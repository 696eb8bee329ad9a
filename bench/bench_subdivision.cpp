// Subdivision evaluation: wrinkle's SubdivisionSurface::eval(face, u, v) against a bare
// OpenSubdiv Far loop (FindPatch + EvaluateBasis + weighted sums) over the same random
// (face, u, v), on the cube and on a 128 × 80 quad torus (10,240 faces). Point, first and
// second derivatives; one thread; double precision. batch_threads: eval_batch on 1 and 2 threads.
//
//   build/release/bench/bench_subdivision
#include <cmath>
#include <memory>
#include <random>

#include <benchmark/benchmark.h>
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/ptexIndices.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include "wrinkle/wrinkle.hpp"

namespace {

using namespace wrinkle;
using namespace OpenSubdiv;

ControlMesh cube() {
  ControlMesh m;
  for (int k = 0; k < 8; ++k)
    m.positions.emplace_back(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                       {1, 3, 7, 5}, {3, 2, 6, 7}, {2, 0, 4, 6}};
  for (const auto& q : f) {
    m.face_sizes.push_back(4);
    for (int k : q) m.face_vertices.push_back(k);
  }
  return m;
}

ControlMesh torus(int nu, int nv) {
  ControlMesh m;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double a = kTwoPi * i / nu, b = kTwoPi * j / nv;
      m.positions.emplace_back((1 + 0.4 * std::cos(b)) * std::cos(a),
                               (1 + 0.4 * std::cos(b)) * std::sin(a), 0.4 * std::sin(b));
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      m.face_sizes.push_back(4);
      const int i1 = (i + 1) % nu, j1 = (j + 1) % nv;
      for (int k : {j * nu + i, j * nu + i1, j1 * nu + i1, j1 * nu + i})
        m.face_vertices.push_back(k);
    }
  return m;
}

struct Point3 {
  double x, y, z;
  void Clear(void* = nullptr) { x = y = z = 0; }
  void AddWithWeight(const Point3& s, double w) { x += w * s.x, y += w * s.y, z += w * s.z; }
};

// The bare Far setup and query, as OpenSubdiv's tutorials write them.
struct BareFar {
  std::unique_ptr<Far::TopologyRefiner> refiner;
  std::unique_ptr<Far::PatchTable> patches;
  std::unique_ptr<Far::PatchMap> map;
  std::vector<Point3> points;
  int faces = 0;

  BareFar(const ControlMesh& mesh, int level) {
    Far::TopologyDescriptor desc;
    desc.numVertices = mesh.vertex_count();
    desc.numFaces = mesh.face_count();
    desc.numVertsPerFace = mesh.face_sizes.data();
    desc.vertIndicesPerFace = mesh.face_vertices.data();
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    refiner.reset(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
    Far::PatchTableFactory::Options po(level);
    po.SetPatchPrecision<double>();
    po.useInfSharpPatch = true;
    po.generateLegacySharpCornerPatches = false;
    refiner->RefineAdaptive(po.GetRefineAdaptiveOptions());
    patches.reset(Far::PatchTableFactory::Create(*refiner, po));
    const int n = refiner->GetNumVerticesTotal();
    points.resize(static_cast<std::size_t>(n + patches->GetNumLocalPoints()));
    for (int i = 0; i < mesh.vertex_count(); ++i)
      points[static_cast<std::size_t>(i)] = {mesh.positions[static_cast<std::size_t>(i)].x(),
                                             mesh.positions[static_cast<std::size_t>(i)].y(),
                                             mesh.positions[static_cast<std::size_t>(i)].z()};
    Far::PrimvarRefinerReal<double> primvar(*refiner);
    Point3* src = points.data();
    for (int l = 1; l <= refiner->GetMaxLevel(); ++l) {
      Point3* dst = src + refiner->GetLevel(l - 1).GetNumVertices();
      primvar.Interpolate(l, src, dst);
      src = dst;
    }
    if (const auto* st = patches->GetLocalPointStencilTable<double>())
      st->UpdateValues(points.data(), points.data() + n);
    map = std::make_unique<Far::PatchMap>(*patches);
    faces = Far::PtexIndices(*refiner).GetNumFaces();
  }

  SurfaceSample eval(int face, double u, double v) const {
    const Far::PatchTable::PatchHandle* h = map->FindPatch(face, u, v);
    double w[20], wu[20], wv[20], wuu[20], wuv[20], wvv[20];
    patches->EvaluateBasis(*h, u, v, w, wu, wv, wuu, wuv, wvv);
    const Far::ConstIndexArray cvs = patches->GetPatchVertices(*h);
    SurfaceSample s;
    for (int k = 0; k < cvs.size(); ++k) {
      const Point3& q = points[static_cast<std::size_t>(cvs[k])];
      const Vec3 P(q.x, q.y, q.z);
      s.p += w[k] * P, s.p_u += wu[k] * P, s.p_v += wv[k] * P;
      s.p_uu += wuu[k] * P, s.p_uv += wuv[k] * P, s.p_vv += wvv[k] * P;
    }
    return s;
  }
};

struct Queries {
  std::vector<int> face;
  std::vector<double> u, v;
  Queries(int faces, std::size_t n) {
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<int> F(0, faces - 1);
    std::uniform_real_distribution<double> U(0, 1);
    for (std::size_t i = 0; i < n; ++i)
      face.push_back(F(rng)), u.push_back(U(rng)), v.push_back(U(rng));
  }
};

constexpr std::size_t kQueries = 1 << 15;

template <class Eval>
void run(benchmark::State& state, const Queries& q, Eval eval) {
  for (auto _ : state) {
    for (std::size_t i = 0; i < kQueries; ++i) {
      // Every field is used, so an inlined loop cannot drop the sums it does not need.
      SurfaceSample s = eval(q.face[i], q.u[i], q.v[i]);
      benchmark::DoNotOptimize(s);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(kQueries));
}

void bench(benchmark::State& state, const ControlMesh& mesh, bool bare) {
  const int level = static_cast<int>(state.range(0));
  if (bare) {
    const BareFar far(mesh, level);
    const Queries q(far.faces, kQueries);
    run(state, q, [&](int f, double u, double v) { return far.eval(f, u, v); });
  } else {
    SubdivisionOptions o;
    o.level = level;
    const SubdivisionPtr s = make_subdivision_surface(mesh, o);
    const Queries q(s->face_count(), kQueries);
    run(state, q, [&](int f, double u, double v) { return s->eval(f, u, v); });
  }
}

// eval_batch of 1 M queries on the 10k-face torus on 1 and 2 threads (BatchSettings): compare
// items_per_second of threads:2 with threads:1.
void batch_threads(benchmark::State& state) {
  static const SubdivisionPtr s = make_subdivision_surface(torus(128, 80), {});
  static const Queries q(s->face_count(), std::size_t{1} << 20);
  static std::vector<SurfaceSample> out(q.u.size());
  const BatchSettings settings{static_cast<int>(state.range(0))};
  for (auto _ : state) {
    s->eval_batch(q.face, q.u, q.v, out, settings);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(q.u.size()));
}

}  // namespace

BENCHMARK(batch_threads)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bench, cube_far, cube(), true)->Arg(10);
BENCHMARK_CAPTURE(bench, cube_wrinkle, cube(), false)->Arg(10);
BENCHMARK_CAPTURE(bench, torus10k_far, torus(128, 80), true)->Arg(10);
BENCHMARK_CAPTURE(bench, torus10k_wrinkle, torus(128, 80), false)->Arg(10);
BENCHMARK_CAPTURE(bench, cube_wrinkle_levels, cube(), false)->DenseRange(2, 10, 2);

BENCHMARK_MAIN();
