// Run-time dispatch of array sincos, exp, pow and powr to SLEEF, and of sincos_turns to our own
// kernels (simd/turns_kernel.hpp): the kernels (core/simd/) are compiled one per
// instruction set, and the widest the CPU has is chosen once from __builtin_cpu_supports.
#include "wrinkle/core/simd_math.hpp"

#include <initializer_list>
#include <limits>

#include "simd/sincos_kernels.hpp"

namespace wrinkle::core::simd {
namespace {

using detail::sincos_avx2;
using detail::sincos_avx512;
using detail::sincos_sse2;

using SincosFn = void (*)(const double*, double*, double*, std::size_t);
using ExpFn = void (*)(const double*, double*, std::size_t);
using PowFn = void (*)(const double*, const double*, double*, std::size_t);

struct Choice {
  SincosFn fn, turns;
  ExpFn exp;
  PowFn pow, powr;
  const char* isa;
};

Choice choose() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f"))
    return {sincos_avx512,      detail::sincos_turns_avx512, detail::exp_avx512,
            detail::pow_avx512, detail::powr_avx512,         "avx512f"};
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    return {sincos_avx2,      detail::sincos_turns_avx2, detail::exp_avx2,
            detail::pow_avx2, detail::powr_avx2,         "avx2"};
  return {sincos_sse2,      detail::sincos_turns_sse2, detail::exp_sse2,
          detail::pow_sse2, detail::powr_sse2,         "sse2"};
}

// One call of each kernel on the special values, so that every page of SLEEF's constants is
// mapped before the first real batch. SLEEF's AVX-512 log loads its result for +inf with a masked
// broadcast from a page that nothing else reads; while no lane is +inf the load is suppressed,
// the page is never faulted in, and every call pays the CPU's assist for a masked load from a
// page not present: measured on a Zen 5 VM, 21 ns per value instead of 0.39 (powr 8 % of a
// footprint-filtered frame). The values below also take every other kernel down its edge paths.
void warm(const Choice& c) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double x[16] = {inf,    -inf,  std::numeric_limits<double>::quiet_NaN(),
                        0.0,    -0.0,  -1.0,
                        1.0,    0.5,   4e-310,
                        1e-300, 1e300, 710.0,
                        -750.0, 1e22,  -1e22,
                        3.0};
  double a[16], b[16];
  c.fn(x, a, b, 16);
  c.turns(x, a, b, 16);
  c.exp(x, a, 16);
  for (const double* y : {x, x + 8}) c.pow(x, y, a, 8), c.powr(x, y, a, 8), c.powr(y, x, a, 8);
}

const Choice& chosen() {
  static const Choice c = [] {
    const Choice r = choose();
    warm(r);
    return r;
  }();
  return c;
}

}  // namespace

void sincos(const double* x, double* s, double* c, std::size_t n) { chosen().fn(x, s, c, n); }

void sincos_turns(const double* t, double* s, double* c, std::size_t n) {
  chosen().turns(t, s, c, n);
}

void exp(const double* x, double* out, std::size_t n) { chosen().exp(x, out, n); }

void pow(const double* x, const double* y, double* out, std::size_t n) {
  chosen().pow(x, y, out, n);
}

void powr(const double* x, const double* y, double* out, std::size_t n) {
  chosen().powr(x, y, out, n);
}

const char* sincos_isa() { return chosen().isa; }

}  // namespace wrinkle::core::simd
