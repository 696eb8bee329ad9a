// AVX2 (with FMA) kernels: SLEEF's sincos, exp and pow, 4 lanes a call, and sincos_turns
// (turns_kernel.hpp). Compiled for AVX2 with FMA only (src/CMakeLists.txt).
#include <sleef.h>

#include "sincos_kernels.hpp"
#include "turns_kernel.hpp"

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

namespace {
struct V256 {
  using D = __m256d;
  static D set(double x) { return _mm256_set1_pd(x); }
  static D mul(D a, D b) { return _mm256_mul_pd(a, b); }
  static D add(D a, D b) { return _mm256_add_pd(a, b); }
  static D sub(D a, D b) { return _mm256_sub_pd(a, b); }
  static D fma(D a, D b, D c) { return _mm256_fmadd_pd(a, b, c); }
  static D fms(D a, D b, D c) { return _mm256_fmsub_pd(a, b, c); }
  static D fnma(D a, D b, D c) { return _mm256_fnmadd_pd(a, b, c); }
  static D round(D x) { return _mm256_round_pd(x, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
  // As V512::place; blendv reads each lane's sign bit, so the bits of k mod 4 are shifted there.
  static void place(D sr, D cr, D kb, D& s, D& c) {
    const __m256i k = _mm256_castpd_si256(kb);
    const D odd = _mm256_castsi256_pd(_mm256_slli_epi64(k, 63));
    const D sneg = _mm256_castsi256_pd(_mm256_slli_epi64(k, 62));
    const D cneg =
        _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_add_epi64(k, _mm256_set1_epi64x(1)), 62));
    const D s1 = _mm256_blendv_pd(sr, cr, odd), c1 = _mm256_blendv_pd(cr, sr, odd);
    s = _mm256_blendv_pd(s1, _mm256_sub_pd(_mm256_setzero_pd(), s1), sneg);
    c = _mm256_blendv_pd(c1, _mm256_sub_pd(_mm256_setzero_pd(), c1), cneg);
  }
};
}  // namespace

// sin 2πt, cos 2πt: 4 lanes a vector, the tail by masked loads and stores (padded with 0).
void sincos_turns_avx2(const double* t, double* s, double* c, std::size_t n) {
  std::size_t i = 0;
  __m256d so, co;
  for (; i + 4 <= n; i += 4) {
    turns::sincos<V256>(_mm256_loadu_pd(t + i), so, co);
    _mm256_storeu_pd(s + i, so);
    _mm256_storeu_pd(c + i, co);
  }
  if (i == n) return;
  const __m256i m = _mm256_cmpgt_epi64(_mm256_set1_epi64x(static_cast<long long>(n - i)),
                                       _mm256_setr_epi64x(0, 1, 2, 3));
  turns::sincos<V256>(_mm256_maskload_pd(t + i, m), so, co);
  _mm256_maskstore_pd(s + i, m, so);
  _mm256_maskstore_pd(c + i, m, co);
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
