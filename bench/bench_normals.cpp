// Normals per second on torus (R = 1, r = 0.4) + waves (a = 0.01, fu = fv = 20), double
// precision, one thread: exact, first-order, and a pbrt-style baseline — exact tangents
// and d·n_u, but forward differences of d with du = dv = 0.0005 (pbrt-v4's BumpMap) —
// each through the scalar path and the batch path.
//
//   build/release/bench/bench_normals --benchmark_counters_tabular=true
#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "wrinkle/core/simd_math.hpp"
#include "wrinkle/wrinkle.hpp"

namespace {

using namespace wrinkle;

constexpr std::size_t kPoints = 1 << 16;

struct Fixture {
  Torus torus{1.0, 0.4};
  Waves waves{0.01, 20, 20};
  std::vector<double> u, v;
  std::vector<Vec3> out;
  Fixture() : u(kPoints), v(kPoints), out(kPoints) {
    set_default_threads(1);  // one thread, as above: the batches would otherwise use every core
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> U(0, 1);
    for (std::size_t i = 0; i < kPoints; ++i) u[i] = U(rng), v[i] = U(rng);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void rate(benchmark::State& state) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(kPoints));
}

// pbrt-v4 BumpMap: p'_u = p_u + (d(u+du) − d(u))/du n + d n_u, likewise v; n' = p'_u × p'_v.
Vec3 pbrt_bump(const Surface& s, const Displacement& b, double u, double v) {
  constexpr double du = 0.0005, dv = 0.0005;
  const SurfaceSample x = s.eval(u, v);
  const SurfaceFrame f = compute_frame(x);
  const double d = b.eval(u, v).d;
  const double ddu = (b.eval(u + du, v).d - d) / du, ddv = (b.eval(u, v + dv).d - d) / dv;
  const Vec3 pu = x.p_u + ddu * f.n + d * f.n_u, pv = x.p_v + ddv * f.n + d * f.n_v;
  return pu.cross(pv).normalized();
}

void scalar(benchmark::State& state, NormalMethod m) {
  Fixture& f = fixture();
  for (auto _ : state) {
    for (std::size_t i = 0; i < kPoints; ++i)
      f.out[i] = displaced_normal(f.torus, f.waves, f.u[i], f.v[i], m);
    benchmark::DoNotOptimize(f.out.data());
  }
  rate(state);
}

void batch(benchmark::State& state, NormalMethod m) {
  Fixture& f = fixture();
  for (auto _ : state) {
    displace_batch(f.torus, f.waves, f.u, f.v, m, {}, f.out);
    benchmark::DoNotOptimize(f.out.data());
  }
  rate(state);
  state.SetLabel(simd::sincos_isa());
}

void pbrt_scalar(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    for (std::size_t i = 0; i < kPoints; ++i)
      f.out[i] = pbrt_bump(f.torus, f.waves, f.u[i], f.v[i]);
    benchmark::DoNotOptimize(f.out.data());
  }
  rate(state);
}

// The baseline over chunks: batch surface evaluation, three batch bump evaluations for the
// forward differences, then the same per-point combination.
void pbrt_batch(benchmark::State& state) {
  Fixture& f = fixture();
  SampleChunk S;
  BumpChunk B0, Bu, Bv;
  double us[kChunk], vs[kChunk];
  for (auto _ : state) {
    for (std::size_t start = 0; start < kPoints; start += kChunk) {
      const double* u = f.u.data() + start;
      const double* v = f.v.data() + start;
      f.torus.eval_chunk(u, v, kChunk, S);
      for (int i = 0; i < kChunk; ++i) us[i] = u[i] + 0.0005, vs[i] = v[i] + 0.0005;
      f.waves.eval_chunk(u, v, kChunk, B0);
      f.waves.eval_chunk(us, v, kChunk, Bu);
      f.waves.eval_chunk(u, vs, kChunk, Bv);
      for (int i = 0; i < kChunk; ++i) {
        const SurfaceSample x = S.get(i);
        const SurfaceFrame fr = compute_frame(x);
        const double d = B0.d[i], ddu = (Bu.d[i] - d) / 0.0005, ddv = (Bv.d[i] - d) / 0.0005;
        const Vec3 pu = x.p_u + ddu * fr.n + d * fr.n_u, pv = x.p_v + ddv * fr.n + d * fr.n_v;
        f.out[start + static_cast<std::size_t>(i)] = pu.cross(pv).normalized();
      }
    }
    benchmark::DoNotOptimize(f.out.data());
  }
  rate(state);
}

// Specular AA's pass (displace_spread_batch): first-order normals and their spread over
// footprints of a pixel's size on the benchmark render (a tenth of a wave period), with the
// surface's curvature (footprint) and without (toksvig), against the normals alone (batch).
void spread(benchmark::State& state, bool curvature) {
  Fixture& f = fixture();
  static const std::vector<Footprint> fps = [] {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> U(-0.004, 0.004);
    std::vector<Footprint> r(kPoints);
    for (auto& x : r) x = Footprint{Vec2(U(rng), U(rng)), Vec2(U(rng), U(rng))};
    return r;
  }();
  std::vector<NormalSpread> spreads(kPoints);
  for (auto _ : state) {
    displace_spread_batch(f.torus, f.waves, f.u, f.v, NormalMethod::first_order, fps, curvature, {},
                          f.out, spreads);
    benchmark::DoNotOptimize(spreads.data());
  }
  rate(state);
}

// Issue 20's scaling goal: 4 M points (u, v uniform) of torus + waves through displace_batch on
// 1 and 2 threads (BatchSettings), exact and first-order normals; compare items_per_second of
// threads:2 with threads:1 (goal ≥ 1.85×, and ≥ 140 M exact normals/s on 2 cores), or read
// `scaling` below, which takes the two in turns.
constexpr std::size_t kScalingPoints = std::size_t{1} << 22;
struct ScalingInput {
  std::vector<double> u, v;
  std::vector<Vec3> out;
  ScalingInput() : u(kScalingPoints), v(kScalingPoints), out(kScalingPoints) {
    std::mt19937_64 rng(43);
    std::uniform_real_distribution<double> U(0, 1);
    for (std::size_t i = 0; i < kScalingPoints; ++i) u[i] = U(rng), v[i] = U(rng);
  }
};
ScalingInput& scaling_input() {
  static ScalingInput in;
  return in;
}

void threads(benchmark::State& state, NormalMethod m) {
  ScalingInput& in = scaling_input();
  Fixture& f = fixture();
  const BatchSettings settings{static_cast<int>(state.range(0))};
  for (auto _ : state) {
    displace_batch(f.torus, f.waves, in.u, in.v, m, {}, in.out, PointMode::displaced, settings);
    benchmark::DoNotOptimize(in.out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(kScalingPoints));
}

// The same ratio from calls on 1 and 2 threads taken in turns within one benchmark, so that
// the machine's drift (this VM's one-thread rate moved by 10 % between runs of the rows above)
// falls on both alike: counters M_per_s_1, M_per_s_2 and speedup (goal ≥ 1.85).
void scaling(benchmark::State& state, NormalMethod m) {
  ScalingInput& in = scaling_input();
  Fixture& f = fixture();
  using Clock = std::chrono::steady_clock;
  double t1 = 0, t2 = 0;
  for (auto _ : state) {
    const auto a = Clock::now();
    displace_batch(f.torus, f.waves, in.u, in.v, m, {}, in.out, PointMode::displaced, {1});
    const auto b = Clock::now();
    displace_batch(f.torus, f.waves, in.u, in.v, m, {}, in.out, PointMode::displaced, {2});
    const auto c = Clock::now();
    benchmark::DoNotOptimize(in.out.data());
    t1 += std::chrono::duration<double>(b - a).count();
    t2 += std::chrono::duration<double>(c - b).count();
    state.SetIterationTime(std::chrono::duration<double>(c - a).count());
  }
  const double points = static_cast<double>(state.iterations()) * kScalingPoints;
  state.counters["M_per_s_1"] = points / t1 / 1e6;
  state.counters["M_per_s_2"] = points / t2 / 1e6;
  state.counters["speedup"] = t1 / t2;
}

}  // namespace

BENCHMARK_CAPTURE(scaling, exact, NormalMethod::exact)
    ->UseManualTime()
    ->MinTime(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(scaling, first_order, NormalMethod::first_order)
    ->UseManualTime()
    ->MinTime(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(threads, exact, NormalMethod::exact)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(threads, first_order, NormalMethod::first_order)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(spread, footprint, true);
BENCHMARK_CAPTURE(spread, toksvig, false);
BENCHMARK_CAPTURE(scalar, exact, NormalMethod::exact);
BENCHMARK_CAPTURE(scalar, first_order, NormalMethod::first_order);
BENCHMARK(pbrt_scalar);
BENCHMARK_CAPTURE(batch, exact, NormalMethod::exact);
BENCHMARK_CAPTURE(batch, first_order, NormalMethod::first_order);
BENCHMARK_CAPTURE(batch, surface_gradient, NormalMethod::surface_gradient);
BENCHMARK(pbrt_batch);

BENCHMARK_MAIN();

namespace {
// Where the time goes: the two chunk evaluations on their own.
void surface_chunks(benchmark::State& state) {
  Fixture& f = fixture();
  SampleChunk S;
  for (auto _ : state) {
    for (std::size_t start = 0; start < kPoints; start += kChunk)
      f.torus.eval_chunk(f.u.data() + start, f.v.data() + start, kChunk, S);
    benchmark::DoNotOptimize(&S);
  }
  rate(state);
}
void bump_chunks(benchmark::State& state) {
  Fixture& f = fixture();
  BumpChunk B;
  for (auto _ : state) {
    for (std::size_t start = 0; start < kPoints; start += kChunk)
      f.waves.eval_chunk(f.u.data() + start, f.v.data() + start, kChunk, B);
    benchmark::DoNotOptimize(&B);
  }
  rate(state);
}
}  // namespace
BENCHMARK(surface_chunks);

namespace {
void bound_batch(benchmark::State& state) {
  Fixture& f = fixture();
  std::vector<double> out(kPoints);
  for (auto _ : state) {
    first_order_error_bound_batch(f.torus, f.waves, f.u, f.v, out);
    benchmark::DoNotOptimize(out.data());
  }
  rate(state);
}
}  // namespace
BENCHMARK(bound_batch);
BENCHMARK(bump_chunks);

// The SIMD math kernels (core/simd_math.hpp) per value, on the fixture's u in [0, 1): sincos,
// exp, powr (exp(y log x), the per-pixel lobe of specular_aa) and sincos_turns (sin 2πu and
// cos 2πu: the surfaces' and waves' kernel). powr costs about exp plus SLEEF's log; on AVX-512 a
// cold page of SLEEF's constants made it 39x exp (before the warm-up in core/simd_math.cpp),
// which this ratio shows.
namespace {
void simd_kernels(benchmark::State& state) {
  Fixture& f = fixture();
  std::vector<double> a(kPoints), b(kPoints), y(kPoints, 64.5);
  for (auto _ : state) {
    switch (state.range(0)) {
      case 0:
        simd::sincos(f.u.data(), a.data(), b.data(), kPoints);
        break;
      case 1:
        simd::exp(f.u.data(), a.data(), kPoints);
        break;
      case 3:
        simd::sincos_turns(f.u.data(), a.data(), b.data(), kPoints);
        break;
      default:
        simd::powr(f.u.data(), y.data(), a.data(), kPoints);
    }
    benchmark::DoNotOptimize(a.data());
  }
  rate(state);
  state.SetLabel(std::string(state.range(0) == 0   ? "sincos "
                             : state.range(0) == 1 ? "exp "
                             : state.range(0) == 3 ? "sincos_turns "
                                                   : "powr ") +
                 simd::sincos_isa());
}
}  // namespace
BENCHMARK(simd_kernels)->Arg(0)->Arg(1)->Arg(2)->Arg(3);

// --- roofline (issue 20) -------------------------------------------------------------------
// What one core could do, measured in this run, against what the batch does.
//
// Peak: independent chains of multiply-adds in the widest vectors the CPU has (AVX-512F, AVX2 +
// FMA, else SSE2 without FMA), an FMA counting two flops. The library is built with
// -ffp-contract=off (the scalar and SIMD paths round alike), so its multiplies and adds are
// separate instructions: the arithmetic alone can reach at most half this peak.
namespace {

#if defined(__x86_64__)
__attribute__((target("avx512f"))) double peak_avx512(long reps) {
  __m512d a[16], m = _mm512_set1_pd(0.999999), c = _mm512_set1_pd(1e-7);
  for (int k = 0; k < 16; ++k) a[k] = _mm512_set1_pd(1.0 + k);
  for (long r = 0; r < reps; ++r)
    for (int k = 0; k < 16; ++k) a[k] = _mm512_fmadd_pd(a[k], m, c);
  alignas(64) double t[8];
  double s = 0;
  for (int k = 0; k < 16; ++k) {
    _mm512_store_pd(t, a[k]);
    for (const double x : t) s += x;
  }
  return s;
}
__attribute__((target("avx2,fma"))) double peak_avx2(long reps) {
  __m256d a[16], m = _mm256_set1_pd(0.999999), c = _mm256_set1_pd(1e-7);
  for (int k = 0; k < 16; ++k) a[k] = _mm256_set1_pd(1.0 + k);
  for (long r = 0; r < reps; ++r)
    for (int k = 0; k < 16; ++k) a[k] = _mm256_fmadd_pd(a[k], m, c);
  alignas(32) double t[4];
  double s = 0;
  for (int k = 0; k < 16; ++k) {
    _mm256_store_pd(t, a[k]);
    s += t[0] + t[1] + t[2] + t[3];
  }
  return s;
}
#endif
double peak_sse2(long reps) {  // no FMA: a multiply and an add, two flops in two instructions
  double a[32];
  for (int k = 0; k < 32; ++k) a[k] = 1.0 + k;
  for (long r = 0; r < reps; ++r)
    for (int k = 0; k < 32; ++k) a[k] = a[k] * 0.999999 + 1e-7;
  double s = 0;
  for (const double x : a) s += x;
  return s;
}

struct Peak {
  double flops_per_s;
  const char* isa;
};

// The best of five 20 ms runs.
Peak measure_peak() {
  int lanes = 2;
  const char* isa = "sse2";
  double (*kernel)(long) = peak_sse2;
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx512f"))
    lanes = 8, isa = "avx512f fma", kernel = peak_avx512;
  else if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    lanes = 4, isa = "avx2 fma", kernel = peak_avx2;
#endif
  const int chains = kernel == peak_sse2 ? 32 / lanes : 16;
  const long reps = 2'000'000;
  double best = 1e30;
  for (int t = 0; t < 5; ++t) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(kernel(reps));
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  // Each chain step is one FMA (two flops) per lane; SSE2's step is a multiply and an add.
  return {2.0 * lanes * chains * static_cast<double>(reps) / best, isa};
}

// Seconds per sincos value of the batch path's kernel (simd::sincos_turns), best of five, on
// turns in [0, 1) as the torus gives them.
double measure_sincos() {
  const std::size_t n = 1 << 14;
  std::vector<double> x(n), s(n), c(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i) / static_cast<double>(n);
  double best = 1e30;
  for (int t = 0; t < 5; ++t) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < 20; ++r) simd::sincos_turns(x.data(), s.data(), c.data(), n);
    benchmark::DoNotOptimize(s.data());
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best / (20.0 * static_cast<double>(n));
}

// Flops a point, counted from the code as written (every +, −, ×, ÷ and √ once; negations,
// compares, selects and rint not counted), for torus + waves:
//   torus_chunk 35 (its angles are u and v turns: no flop)                     = 35
//   wave_phases 2 + waves_chunk 6                                               =  8
//   first_fundamental (E F G 15, p_u × p_v 9, J 6, degenerate test 2, 1/J 1, n 3) = 36
//   the rest of frame (L M N 15, 1/(J J) 2, n_u and n_v 2 × 17)                  = 51
//   exact_cross (a, b 12, three cross products 27, d_u· and d_v· 6, sums 6)     = 51
//   normalize 10 (the exact one also tests |p'_u × p'_v|²: two compares, not counted)
//   first_order (1/J 1, two cross products 18, d_u· d_v· 6, − 3, (1/J)· 3, n + 3) = 34
// exact: 35 + 8 + 36 + 51 + 51 + 10 = 191; first-order: 35 + 8 + 36 + 34 + 10 = 123
// (the frame's second half is dead code there, which the compiler removes). Both make four
// sincos values a point (torus 2, waves 2).
constexpr double kFlopsExact = 191, kFlopsFirstOrder = 123, kSincosPerPoint = 4;

void roofline(benchmark::State& state, NormalMethod m) {
  static const Peak peak = measure_peak();
  static const double sincos_s = measure_sincos();
  Fixture& f = fixture();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    displace_batch(f.torus, f.waves, f.u, f.v, m, {}, f.out);
    benchmark::DoNotOptimize(f.out.data());
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double ns = 1e9 * elapsed / (static_cast<double>(state.iterations()) * kPoints);
  rate(state);
  const double flops = m == NormalMethod::exact ? kFlopsExact : kFlopsFirstOrder;
  // The floor of a point's time: its arithmetic at the peak rate plus its sincos at the kernel's.
  const double floor_ns = 1e9 * (flops / peak.flops_per_s + kSincosPerPoint * sincos_s);
  state.counters["flops/pt"] = flops;
  state.counters["sincos/pt"] = kSincosPerPoint;
  state.counters["peak_GF/s"] = peak.flops_per_s * 1e-9;
  state.counters["sincos_ns"] = sincos_s * 1e9;
  state.counters["limit_ns"] = floor_ns;
  // Achieved: the arithmetic's rate and its fraction of the peak, and the floor's fraction of
  // the measured time a point (1 would be at the limit).
  state.counters["ns/pt"] = ns;
  state.counters["GF/s"] = flops / ns;
  state.counters["of_peak"] = flops / ns / (peak.flops_per_s * 1e-9);
  state.counters["of_limit"] = floor_ns / ns;
  state.SetLabel(peak.isa);
}

}  // namespace
BENCHMARK_CAPTURE(roofline, exact, NormalMethod::exact);
BENCHMARK_CAPTURE(roofline, first_order, NormalMethod::first_order);
