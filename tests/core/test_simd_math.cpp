// The run-time dispatched sincos, exp and pow (core/simd_math.hpp) and every kernel this CPU can run.
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "../../src/core/simd/sincos_kernels.hpp"
#include "wrinkle/core/simd_math.hpp"

using namespace wrinkle;

namespace {

using Kernel = void (*)(const double*, double*, double*, std::size_t);

// Largest error of `fn` against the C library, in units of 2^-52 · max(1, |value|), over
// arrays of every length 0 … 40 (full vectors and every tail) with seeded random arguments.
double worst_error(Kernel fn) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> angle(-40.0, 40.0);
  double worst = 0;
  for (std::size_t n = 0; n <= 40; ++n) {
    std::vector<double> x(n), s(n, 9.0), c(n, 9.0);
    for (double& a : x) a = angle(rng);
    fn(x.data(), s.data(), c.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      const double es = std::abs(s[i] - std::sin(x[i])) / std::max(1.0, std::abs(std::sin(x[i])));
      const double ec = std::abs(c[i] - std::cos(x[i])) / std::max(1.0, std::abs(std::cos(x[i])));
      worst = std::max({worst, es / 0x1p-52, ec / 0x1p-52});
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("Dispatched sincos and each kernel the CPU runs agree with the C library",
          "[core][simd]") {
  // SLEEF's u10 kernels are within 1 ulp, the C library within 1 ulp: 2 ulp apart at most.
  INFO("dispatched to " << simd::sincos_isa());
  CHECK(worst_error(simd::sincos) <= 2.0);
  CHECK(worst_error(detail::sincos_sse2) <= 2.0);
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    CHECK(worst_error(detail::sincos_avx2) <= 2.0);
  if (__builtin_cpu_supports("avx512f")) CHECK(worst_error(detail::sincos_avx512) <= 2.0);
}

namespace {

// Largest relative error of exp (on [−40, 40]) and of pow (x in (0, 1], y in [0, 2000]: the
// specular lobes) against the C library, in units of 2^-52, over every length 0 … 40.
double worst_exp(void (*fn)(const double*, double*, std::size_t)) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> arg(-40.0, 40.0);
  double worst = 0;
  for (std::size_t n = 0; n <= 40; ++n) {
    std::vector<double> x(n), y(n, 9.0);
    for (double& a : x) a = arg(rng);
    fn(x.data(), y.data(), n);
    for (std::size_t i = 0; i < n; ++i)
      worst = std::max(worst, std::abs(y[i] - std::exp(x[i])) / std::exp(x[i]) / 0x1p-52);
  }
  return worst;
}

double worst_pow(void (*fn)(const double*, const double*, double*, std::size_t)) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> base(1e-3, 1.0), expo(0.0, 2000.0);
  double worst = 0;
  for (std::size_t n = 0; n <= 40; ++n) {
    std::vector<double> x(n), e(n), y(n, 9.0);
    for (std::size_t i = 0; i < n; ++i) x[i] = base(rng), e[i] = expo(rng);
    fn(x.data(), e.data(), y.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = std::pow(x[i], e[i]);
      if (r < 1e-300) continue;  // subnormal results: absolute error only
      worst = std::max(worst, std::abs(y[i] - r) / r / 0x1p-52);
    }
  }
  return worst;
}

// powr's error relative to its bound (2 + 3.5 |y ln x|) ulp, the worst over the same inputs
// as worst_pow (≤ 1 where it holds); and x = 1 and x = 0 give 1 and 0 exactly.
double worst_powr(void (*fn)(const double*, const double*, double*, std::size_t)) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> base(1e-3, 1.0), expo(0.0, 2000.0);
  double worst = 0;
  for (std::size_t n = 0; n <= 40; ++n) {
    std::vector<double> x(n), e(n), y(n, 9.0);
    for (std::size_t i = 0; i < n; ++i) x[i] = base(rng), e[i] = expo(rng);
    if (n > 2) x[0] = 1.0, x[1] = 0.0, e[1] = 3.0;
    fn(x.data(), e.data(), y.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = std::pow(x[i], e[i]);
      if (x[i] == 1.0 || x[i] == 0.0) {
        worst = std::max(worst, y[i] == r ? 0.0 : 1e9);
        continue;
      }
      if (r < 1e-300) continue;  // subnormal results: absolute error only
      const double bound = 2 + 3.5 * std::abs(e[i] * std::log(x[i]));
      worst = std::max(worst, std::abs(y[i] - r) / r / 0x1p-52 / bound);
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("powr: exp(y log x) within its documented bound, dispatched and per kernel",
          "[core][simd]") {
  CHECK(worst_powr(simd::powr) <= 1.0);
  CHECK(worst_powr(detail::powr_sse2) <= 1.0);
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    CHECK(worst_powr(detail::powr_avx2) <= 1.0);
  if (__builtin_cpu_supports("avx512f")) CHECK(worst_powr(detail::powr_avx512) <= 1.0);
}

TEST_CASE("Dispatched exp and pow and each kernel the CPU runs agree with the C library",
          "[core][simd]") {
  CHECK(worst_exp(simd::exp) <= 2.0);
  CHECK(worst_exp(detail::exp_sse2) <= 2.0);
  CHECK(worst_pow(simd::pow) <= 2.0);
  CHECK(worst_pow(detail::pow_sse2) <= 2.0);
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    CHECK(worst_exp(detail::exp_avx2) <= 2.0);
    CHECK(worst_pow(detail::pow_avx2) <= 2.0);
  }
  if (__builtin_cpu_supports("avx512f")) {
    CHECK(worst_exp(detail::exp_avx512) <= 2.0);
    CHECK(worst_pow(detail::pow_avx512) <= 2.0);
  }
}
