// SSE2 sincos: two lanes per SLEEF call (the x86-64 baseline; the tails of the wider kernels).
#include <cmath>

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

// sin 2πt, cos 2πt without fused multiply-adds: the same exact reduction as the wider kernels
// (turns_kernel.hpp), then the C library's sin and cos of 2π r, r in [−1/8, 1/8]: 2π and 2π r are
// rounded before the library's ½ ulp, within 2 ulp in all (measured 1.78). For CPUs before AVX2.
void sincos_turns_sse2(const double* t, double* s, double* c, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const double q = std::nearbyint(4 * t[i]), r = t[i] - 0.25 * q;
    const double k = q - 4 * std::nearbyint(0.25 * q), a = 6.283185307179586 * r;
    const double sr = std::sin(a), cr = std::cos(a);
    const long m = std::isfinite(k) ? (static_cast<long>(k) + 4) % 4 : 0;
    const double s1 = m % 2 ? cr : sr, c1 = m % 2 ? sr : cr;
    s[i] = m >= 2 ? 0.0 - s1 : s1;
    c[i] = m == 1 || m == 2 ? 0.0 - c1 : c1;
  }
}

// exp and pow, 2 lanes per call, the tail padded into one full vector (1.0: finite everywhere).
void exp_sse2(const double* x, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) _mm_storeu_pd(out + i, Sleef_expd2_u10sse2(_mm_loadu_pd(x + i)));
  if (i == n) return;
  double in[2] = {}, o[2];  // the tail, padded with 0 (finite everywhere)
  for (std::size_t k = i; k < n; ++k) in[k - i] = x[k];
  _mm_storeu_pd(o, Sleef_expd2_u10sse2(_mm_loadu_pd(in)));
  for (std::size_t k = i; k < n; ++k) out[k] = o[k - i];
}

void pow_sse2(const double* x, const double* y, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2)
    _mm_storeu_pd(out + i, Sleef_powd2_u10sse2(_mm_loadu_pd(x + i), _mm_loadu_pd(y + i)));
  if (i == n) return;
  double a[2], b[2], o[2];  // the tail, padded with 1 (finite everywhere)
  for (std::size_t k = 0; k < 2; ++k) a[k] = b[k] = 1.0;
  for (std::size_t k = i; k < n; ++k) a[k - i] = x[k], b[k - i] = y[k];
  _mm_storeu_pd(o, Sleef_powd2_u10sse2(_mm_loadu_pd(a), _mm_loadu_pd(b)));
  for (std::size_t k = i; k < n; ++k) out[k] = o[k - i];
}

// powr: exp(y · log x), SLEEF's 3.5-ulp log, the tail padded with 1.
void powr_sse2(const double* x, const double* y, double* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2)
    _mm_storeu_pd(out + i, Sleef_expd2_u10sse2(_mm_mul_pd(
                               _mm_loadu_pd(y + i), Sleef_logd2_u35sse2(_mm_loadu_pd(x + i)))));
  if (i == n) return;
  double a[2], b[2], o[2];
  for (std::size_t k = 0; k < 2; ++k) a[k] = b[k] = 1.0;
  for (std::size_t k = i; k < n; ++k) a[k - i] = x[k], b[k - i] = y[k];
  _mm_storeu_pd(
      o, Sleef_expd2_u10sse2(_mm_mul_pd(_mm_loadu_pd(b), Sleef_logd2_u35sse2(_mm_loadu_pd(a)))));
  for (std::size_t k = i; k < n; ++k) out[k] = o[k - i];
}

}  // namespace wrinkle::detail
