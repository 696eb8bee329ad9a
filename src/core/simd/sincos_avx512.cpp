// AVX-512F sincos: 8 lanes per SLEEF call; compiled for AVX-512F only (src/CMakeLists.txt).
#include <sleef.h>

#include "sincos_kernels.hpp"

namespace wrinkle::detail {

void sincos_avx512(const double* x, double* s, double* c, std::size_t n) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const Sleef___m512d_2 r = Sleef_sincosd8_u10avx512f(_mm512_loadu_pd(x + i));
    _mm512_storeu_pd(s + i, r.x);
    _mm512_storeu_pd(c + i, r.y);
  }
  if (i < n) {  // the tail, padded with zeros into one full vector
    double in[8] = {}, so[8], co[8];
    for (std::size_t k = i; k < n; ++k) in[k - i] = x[k];
    const Sleef___m512d_2 r = Sleef_sincosd8_u10avx512f(_mm512_loadu_pd(in));
    _mm512_storeu_pd(so, r.x);
    _mm512_storeu_pd(co, r.y);
    for (std::size_t k = i; k < n; ++k) s[k] = so[k - i], c[k] = co[k - i];
  }
}

// exp and pow, 8 lanes per call, the tail padded into one full vector (1.0: finite everywhere).
void exp_avx512(const double* x, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    _mm512_storeu_pd(out + i, Sleef_expd8_u10avx512f(_mm512_loadu_pd(x + i)));
  if (i == n) return;
  double in[8] = {}, o[8];  // the tail, padded with 0 (finite everywhere)
  for (std::size_t k = i; k < n; ++k) in[k - i] = x[k];
  _mm512_storeu_pd(o, Sleef_expd8_u10avx512f(_mm512_loadu_pd(in)));
  for (std::size_t k = i; k < n; ++k) out[k] = o[k - i];
}

void pow_avx512(const double* x, const double* y, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    _mm512_storeu_pd(out + i,
                     Sleef_powd8_u10avx512f(_mm512_loadu_pd(x + i), _mm512_loadu_pd(y + i)));
  if (i == n) return;
  double a[8], b[8], o[8];  // the tail, padded with 1 (finite everywhere)
  for (std::size_t k = 0; k < 8; ++k) a[k] = b[k] = 1.0;
  for (std::size_t k = i; k < n; ++k) a[k - i] = x[k], b[k - i] = y[k];
  _mm512_storeu_pd(o, Sleef_powd8_u10avx512f(_mm512_loadu_pd(a), _mm512_loadu_pd(b)));
  for (std::size_t k = i; k < n; ++k) out[k] = o[k - i];
}

// powr: exp(y · log x), SLEEF's 3.5-ulp log, the tail padded with 1.
void powr_avx512(const double* x, const double* y, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    _mm512_storeu_pd(out + i,
                     Sleef_expd8_u10avx512f(_mm512_mul_pd(
                         _mm512_loadu_pd(y + i), Sleef_logd8_u35avx512f(_mm512_loadu_pd(x + i)))));
  if (i == n) return;
  double a[8], b[8], o[8];
  for (std::size_t k = 0; k < 8; ++k) a[k] = b[k] = 1.0;
  for (std::size_t k = i; k < n; ++k) a[k - i] = x[k], b[k - i] = y[k];
  _mm512_storeu_pd(o, Sleef_expd8_u10avx512f(_mm512_mul_pd(
                          _mm512_loadu_pd(b), Sleef_logd8_u35avx512f(_mm512_loadu_pd(a)))));
  for (std::size_t k = i; k < n; ++k) out[k] = o[k - i];
}

}  // namespace wrinkle::detail
