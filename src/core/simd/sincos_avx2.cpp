// AVX2 (with FMA) sincos: 4 lanes per SLEEF call; compiled for AVX2 (with FMA) only (src/CMakeLists.txt).
#include <sleef.h>

#include "sincos_kernels.hpp"

namespace wrinkle::detail {

void sincos_avx2(const double* x, double* s, double* c, std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const Sleef___m256d_2 r = Sleef_sincosd4_u10avx2(_mm256_loadu_pd(x + i));
    _mm256_storeu_pd(s + i, r.x);
    _mm256_storeu_pd(c + i, r.y);
  }
  if (i < n) {  // the tail, padded with zeros into one full vector
    double in[4] = {}, so[4], co[4];
    for (std::size_t k = i; k < n; ++k) in[k - i] = x[k];
    const Sleef___m256d_2 r = Sleef_sincosd4_u10avx2(_mm256_loadu_pd(in));
    _mm256_storeu_pd(so, r.x);
    _mm256_storeu_pd(co, r.y);
    for (std::size_t k = i; k < n; ++k) s[k] = so[k - i], c[k] = co[k - i];
  }
}

// exp and pow, 4 lanes per call, the tail padded into one full vector (1.0: finite everywhere).
void exp_avx2(const double* x, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) _mm256_storeu_pd(out + i, Sleef_expd4_u10avx2(_mm256_loadu_pd(x + i)));
  if (i == n) return;
  double in[4] = {}, o[4];  // the tail, padded with 0 (finite everywhere)
  for (std::size_t k = i; k < n; ++k) in[k - i] = x[k];
  _mm256_storeu_pd(o, Sleef_expd4_u10avx2(_mm256_loadu_pd(in)));
  for (std::size_t k = i; k < n; ++k) out[k] = o[k - i];
}

void pow_avx2(const double* x, const double* y, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    _mm256_storeu_pd(out + i, Sleef_powd4_u10avx2(_mm256_loadu_pd(x + i), _mm256_loadu_pd(y + i)));
  if (i == n) return;
  double a[4], b[4], o[4];  // the tail, padded with 1 (finite everywhere)
  for (std::size_t k = 0; k < 4; ++k) a[k] = b[k] = 1.0;
  for (std::size_t k = i; k < n; ++k) a[k - i] = x[k], b[k - i] = y[k];
  _mm256_storeu_pd(o, Sleef_powd4_u10avx2(_mm256_loadu_pd(a), _mm256_loadu_pd(b)));
  for (std::size_t k = i; k < n; ++k) out[k] = o[k - i];
}

// powr: exp(y · log x), SLEEF's 3.5-ulp log, the tail padded with 1.
void powr_avx2(const double* x, const double* y, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    _mm256_storeu_pd(
        out + i, Sleef_expd4_u10avx2(_mm256_mul_pd(_mm256_loadu_pd(y + i),
                                                   Sleef_logd4_u35avx2(_mm256_loadu_pd(x + i)))));
  if (i == n) return;
  double a[4], b[4], o[4];
  for (std::size_t k = 0; k < 4; ++k) a[k] = b[k] = 1.0;
  for (std::size_t k = i; k < n; ++k) a[k - i] = x[k], b[k - i] = y[k];
  _mm256_storeu_pd(o, Sleef_expd4_u10avx2(_mm256_mul_pd(_mm256_loadu_pd(b),
                                                        Sleef_logd4_u35avx2(_mm256_loadu_pd(a)))));
  for (std::size_t k = i; k < n; ++k) out[k] = o[k - i];
}

}  // namespace wrinkle::detail
