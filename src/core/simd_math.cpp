// Run-time dispatch of array sincos to SLEEF.
//
// sleef.h declares its AVX and AVX-512 entry points only when the translation unit is
// compiled for them, so each width lives in a function compiled with a target attribute
// and includes the header's types via GCC's always-available intrinsic headers. The
// choice is made once from __builtin_cpu_supports.
#include "wrinkle/core/simd_math.hpp"

#include <cmath>

#include <immintrin.h>

extern "C" {
// SLEEF 3.5 ABI (libsleef.so): structs of two vectors returned by value.
struct WrinkleSleefM128d2 {
  __m128d x, y;
};
struct WrinkleSleefM256d2 {
  __m256d x, y;
};
struct WrinkleSleefM512d2 {
  __m512d x, y;
};
WrinkleSleefM128d2 Sleef_sincosd2_u10sse2(__m128d);
// The target attributes make the vector ABI explicit (clang refuses AVX arguments otherwise).
__attribute__((target("avx2,fma"))) WrinkleSleefM256d2 Sleef_sincosd4_u10avx2(__m256d);
__attribute__((target("avx512f"))) WrinkleSleefM512d2 Sleef_sincosd8_u10avx512f(__m512d);
}

namespace wrinkle::core::simd {
namespace {

void sincos_scalar_tail(const double* x, double* s, double* c, std::size_t n) {
  // Pad the tail into one SSE2 vector so that every element uses the same kernel.
  for (std::size_t i = 0; i < n; i += 2) {
    double in[2] = {x[i], i + 1 < n ? x[i + 1] : 0.0};
    const WrinkleSleefM128d2 r = Sleef_sincosd2_u10sse2(_mm_loadu_pd(in));
    double so[2], co[2];
    _mm_storeu_pd(so, r.x);
    _mm_storeu_pd(co, r.y);
    s[i] = so[0];
    c[i] = co[0];
    if (i + 1 < n) {
      s[i + 1] = so[1];
      c[i + 1] = co[1];
    }
  }
}

void sincos_sse2(const double* x, double* s, double* c, std::size_t n) {
  sincos_scalar_tail(x, s, c, n);
}

__attribute__((target("avx2,fma"))) void sincos_avx2(const double* x, double* s, double* c,
                                                     std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const WrinkleSleefM256d2 r = Sleef_sincosd4_u10avx2(_mm256_loadu_pd(x + i));
    _mm256_storeu_pd(s + i, r.x);
    _mm256_storeu_pd(c + i, r.y);
  }
  if (i < n) {
    double in[4] = {0, 0, 0, 0}, so[4], co[4];
    for (std::size_t k = i; k < n; ++k) in[k - i] = x[k];
    const WrinkleSleefM256d2 r = Sleef_sincosd4_u10avx2(_mm256_loadu_pd(in));
    _mm256_storeu_pd(so, r.x);
    _mm256_storeu_pd(co, r.y);
    for (std::size_t k = i; k < n; ++k) {
      s[k] = so[k - i];
      c[k] = co[k - i];
    }
  }
}

__attribute__((target("avx512f"))) void sincos_avx512(const double* x, double* s, double* c,
                                                      std::size_t n) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const WrinkleSleefM512d2 r = Sleef_sincosd8_u10avx512f(_mm512_loadu_pd(x + i));
    _mm512_storeu_pd(s + i, r.x);
    _mm512_storeu_pd(c + i, r.y);
  }
  if (i < n) {
    alignas(64) double in[8] = {0, 0, 0, 0, 0, 0, 0, 0}, so[8], co[8];
    for (std::size_t k = i; k < n; ++k) in[k - i] = x[k];
    const WrinkleSleefM512d2 r = Sleef_sincosd8_u10avx512f(_mm512_load_pd(in));
    _mm512_store_pd(so, r.x);
    _mm512_store_pd(co, r.y);
    for (std::size_t k = i; k < n; ++k) {
      s[k] = so[k - i];
      c[k] = co[k - i];
    }
  }
}

using SincosFn = void (*)(const double*, double*, double*, std::size_t);

struct Choice {
  SincosFn fn;
  const char* isa;
};

Choice choose() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return {sincos_avx512, "avx512f"};
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return {sincos_avx2, "avx2"};
  return {sincos_sse2, "sse2"};
}

const Choice& chosen() {
  static const Choice c = choose();
  return c;
}

}  // namespace

void sincos(const double* x, double* s, double* c, std::size_t n) { chosen().fn(x, s, c, n); }

const char* sincos_isa() { return chosen().isa; }

}  // namespace wrinkle::core::simd
