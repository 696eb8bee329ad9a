// The run-time dispatched sincos, exp and pow (core/simd_math.hpp) and every kernel this CPU can run.
#include <algorithm>
#include <cmath>
#include <limits>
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

namespace {

// sin 2πt and cos 2πt in long double (x87: a 64-bit significand, 11 bits beyond double) from the
// exact reduction t = r + k/4.
void turns_reference(double t, long double& s, long double& c) {
  constexpr long double two_pi = 6.283185307179586476925286766559005768L;
  const long double q = std::nearbyint(4.0L * t), a = two_pi * (t - q / 4);
  const long double sa = std::sin(a), ca = std::cos(a);
  switch (((static_cast<long long>(std::fmod(q, 4.0L)) % 4) + 4) % 4) {
    case 0:
      s = sa, c = ca;
      break;
    case 1:
      s = ca, c = -sa;
      break;
    case 2:
      s = -sa, c = -ca;
      break;
    default:
      s = -ca, c = sa;
  }
}

// `got`'s error in units of the last place of `want` rounded to double.
double ulps(double got, long double want) {
  const double w = std::abs(static_cast<double>(want));
  const double ulp = w == 0 ? 0x1p-1074 : std::nextafter(w, 2 * w + 1) - w;
  return static_cast<double>(std::abs(got - want) / ulp);
}

// The worst error of a turns kernel in ulps over every length 0 … 40 (full vectors and each
// tail) and then 256 k seeded turns of each scale: within a few turns, small (1e−3, 1e−12),
// large (up to 1e9 turns), and a hair from quarter turns, where sin or cos is near 0.
double worst_turns(Kernel fn) {
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> quarter(-40, 40);
  double worst = 0;
  auto check = [&](const std::vector<double>& t) {
    std::vector<double> s(t.size(), 9.0), c(t.size(), 9.0);
    fn(t.data(), s.data(), c.data(), t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      long double rs, rc;
      turns_reference(t[i], rs, rc);
      worst = std::max({worst, ulps(s[i], rs), ulps(c[i], rc)});
    }
  };
  for (std::size_t n = 0; n <= 40; ++n) {
    std::vector<double> t(n);
    for (double& x : t) x = 3 * unit(rng);
    check(t);
  }
  for (int scale = 0; scale < 5; ++scale) {
    std::vector<double> t(1 << 18);
    for (double& x : t) {
      const double u = unit(rng);
      x = scale == 0   ? 3 * u
          : scale == 1 ? 1e-3 * u
          : scale == 2 ? 1e-12 * u
          : scale == 3 ? 1e9 * u
                       : quarter(rng) / 4.0 + 1e-9 * u;
    }
    check(t);
  }
  return worst;
}

// Exact quarter turns, up to the largest double (every double from 2⁵² on is a whole number of
// turns), give exact 0 and ±1, zeros positive; whole turns repeat to the bit; NaN and ±∞ give
// NaN. Returns how many of these facts fail.
int turns_exact_failures(Kernel fn) {
  std::vector<double> t;
  for (int k = -12; k <= 12; ++k) t.push_back(k / 4.0);
  const double top = std::numeric_limits<double>::max();
  for (const double big : {0x1p40 + 0.25, -0x1p40 - 0.75, 0x1p52, -0x1p53, 1e300, 1e308, -top})
    t.push_back(big);
  std::vector<double> s(t.size()), c(t.size());
  fn(t.data(), s.data(), c.data(), t.size());
  int failures = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    long double rs, rc;
    turns_reference(t[i], rs, rc);
    const bool ok = s[i] == static_cast<double>(rs) && c[i] == static_cast<double>(rc) &&
                    !(s[i] == 0 && std::signbit(s[i])) && !(c[i] == 0 && std::signbit(c[i]));
    failures += !ok;
  }
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> a(64), b(64), sa(64), ca(64), sb(64), cb(64);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = std::ldexp(std::floor(std::ldexp(unit(rng), 30)), -30);  // 30 bits: a + 1000 is exact
    b[i] = a[i] + (i % 2 ? 1000.0 : -7.0);
  }
  fn(a.data(), sa.data(), ca.data(), a.size());
  fn(b.data(), sb.data(), cb.data(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) failures += sa[i] != sb[i] || ca[i] != cb[i];
  const double odd[3] = {std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity()};
  double so[3], co[3];
  fn(odd, so, co, 3);
  for (int i = 0; i < 3; ++i) failures += !std::isnan(so[i]) || !std::isnan(co[i]);
  return failures;
}

}  // namespace

TEST_CASE("sincos_turns: sin 2πt and cos 2πt within 1 ulp, exact at quarter turns",
          "[core][simd][issue20]") {
  // The fused kernels round about once (measured 0.73 ulp). The SSE2 one carries 2π r's error
  // past the C library's sin and cos, whose ½ ulp and the last addition's ½ remain: measured
  // 1.01 (1.78 when it took the rounded 2π r alone).
  INFO("dispatched to " << simd::sincos_isa());
  CHECK(turns_exact_failures(simd::sincos_turns) == 0);
  CHECK(turns_exact_failures(detail::sincos_turns_sse2) == 0);
  CHECK(worst_turns(detail::sincos_turns_sse2) <= 1.1);
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx2) {
    CHECK(worst_turns(detail::sincos_turns_avx2) <= 1.0);
    CHECK(turns_exact_failures(detail::sincos_turns_avx2) == 0);
  }
  if (avx512) {
    CHECK(worst_turns(detail::sincos_turns_avx512) <= 1.0);
    CHECK(turns_exact_failures(detail::sincos_turns_avx512) == 0);
  }
  if (avx2 && avx512) {  // the same operations in the same order: the same bits
    std::mt19937_64 rng(43);
    std::uniform_real_distribution<double> unit(-4.0, 4.0);
    std::vector<double> t(4099), s2(t.size()), c2(t.size()), s5(t.size()), c5(t.size());
    for (double& x : t) x = unit(rng);
    detail::sincos_turns_avx2(t.data(), s2.data(), c2.data(), t.size());
    detail::sincos_turns_avx512(t.data(), s5.data(), c5.data(), t.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < t.size(); ++i) differ += s2[i] != s5[i] || c2[i] != c5[i];
    CHECK(differ == 0);
  }
}
