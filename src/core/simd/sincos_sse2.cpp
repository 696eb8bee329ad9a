// SSE2 sincos: two lanes per SLEEF call (the x86-64 baseline; the tails of the wider kernels).
#include <sleef.h>

#include "sincos_kernels.hpp"

namespace wrinkle::detail {

void sincos_sse2(const double* x, double* s, double* c, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 2) {
    // A lone last element is padded into a full vector: every element uses the same kernel.
    double in[2] = {x[i], i + 1 < n ? x[i + 1] : 0.0}, so[2], co[2];
    const Sleef___m128d_2 r = Sleef_sincosd2_u10sse2(_mm_loadu_pd(in));
    _mm_storeu_pd(so, r.x);
    _mm_storeu_pd(co, r.y);
    for (std::size_t k = 0; k < 2 && i + k < n; ++k) s[i + k] = so[k], c[i + k] = co[k];
  }
}

// exp and pow, 2 lanes per call, the tail padded into one full vector (1.0: finite everywhere).
void exp_sse2(const double* x, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 2) {
    double in[2], o[2];
    for (std::size_t k = 0; k < 2; ++k) in[k] = i + k < n ? x[i + k] : 0.0;
    _mm_storeu_pd(o, Sleef_expd2_u10sse2(_mm_loadu_pd(in)));
    for (std::size_t k = 0; k < 2 && i + k < n; ++k) out[i + k] = o[k];
  }
}

void pow_sse2(const double* x, const double* y, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 2) {
    double a[2], b[2], o[2];
    for (std::size_t k = 0; k < 2; ++k)
      a[k] = i + k < n ? x[i + k] : 1.0, b[k] = i + k < n ? y[i + k] : 1.0;
    _mm_storeu_pd(o, Sleef_powd2_u10sse2(_mm_loadu_pd(a), _mm_loadu_pd(b)));
    for (std::size_t k = 0; k < 2 && i + k < n; ++k) out[i + k] = o[k];
  }
}

}  // namespace wrinkle::detail
