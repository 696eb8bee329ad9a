// Run-time dispatch of array sincos, exp, pow and powr to SLEEF: the kernels (core/simd/) are compiled one per
// instruction set, and the widest the CPU has is chosen once from __builtin_cpu_supports.
#include "wrinkle/core/simd_math.hpp"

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
  SincosFn fn;
  ExpFn exp;
  PowFn pow, powr;
  const char* isa;
};

Choice choose() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f"))
    return {sincos_avx512, detail::exp_avx512, detail::pow_avx512, detail::powr_avx512, "avx512f"};
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    return {sincos_avx2, detail::exp_avx2, detail::pow_avx2, detail::powr_avx2, "avx2"};
  return {sincos_sse2, detail::exp_sse2, detail::pow_sse2, detail::powr_sse2, "sse2"};
}

const Choice& chosen() {
  static const Choice c = choose();
  return c;
}

}  // namespace

void sincos(const double* x, double* s, double* c, std::size_t n) { chosen().fn(x, s, c, n); }

void exp(const double* x, double* out, std::size_t n) { chosen().exp(x, out, n); }

void pow(const double* x, const double* y, double* out, std::size_t n) {
  chosen().pow(x, y, out, n);
}

void powr(const double* x, const double* y, double* out, std::size_t n) {
  chosen().powr(x, y, out, n);
}

const char* sincos_isa() { return chosen().isa; }

}  // namespace wrinkle::core::simd
