// SSE2 kernels (the x86-64 baseline): SLEEF's sincos, exp and pow, two lanes a call, and
// sincos_turns with the C library.
#include <cmath>

#include <sleef.h>

#include "sincos_kernels.hpp"
#include "turns_kernel.hpp"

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

// sin 2πt, cos 2πt without fused multiply-adds (CPUs before AVX2): the same exact reduction as
// the wider kernels (turns_kernel.hpp), then a = 2π r rounded and its error e (2π as hi + lo,
// hi · r split exactly by Dekker's product), and sin(a + e) = sin a + e cos a, cos(a + e) =
// cos a − e sin a with the C library's sin a and cos a: its ½ ulp and the last addition's ½
// remain (measured 1.01 ulp; 1.78 from the rounded 2π r alone).
void sincos_turns_sse2(const double* t, double* s, double* c, std::size_t n) {
  constexpr double kHi = turns::kTwoPiHi, kLo = turns::kTwoPiLo, kSplit = 134217729.0;  // 2²⁷ + 1
  constexpr double kHiS = kSplit * kHi, kHiH = kHiS - (kHiS - kHi),
                   kHiL = kHi - kHiH;  // 26 + 27 bits
  for (std::size_t i = 0; i < n; ++i) {
    const double f = t[i] - std::nearbyint(t[i]), k = std::nearbyint(4 * f), r = f - 0.25 * k;
    const double a = kHi * r;
    const double rs = kSplit * r, rh = rs - (rs - r), rl = r - rh;
    const double e = (((kHiH * rh - a) + kHiH * rl + kHiL * rh) + kHiL * rl) + kLo * r;
    const double sa = std::sin(a), ca = std::cos(a);
    const double sr = sa + e * ca, cr = ca - e * sa;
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
