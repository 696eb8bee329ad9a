// AVX-512F kernels: SLEEF's sincos, exp and pow, 8 lanes a call, and sincos_turns
// (turns_kernel.hpp). Compiled for AVX-512F only (src/CMakeLists.txt).
#include <sleef.h>

#include "sincos_kernels.hpp"
#include "turns_kernel.hpp"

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

namespace {
struct V512 {
  using D = __m512d;
  static D set(double x) { return _mm512_set1_pd(x); }
  static D mul(D a, D b) { return _mm512_mul_pd(a, b); }
  static D add(D a, D b) { return _mm512_add_pd(a, b); }
  static D sub(D a, D b) { return _mm512_sub_pd(a, b); }
  static D fma(D a, D b, D c) { return _mm512_fmadd_pd(a, b, c); }
  static D fms(D a, D b, D c) { return _mm512_fmsub_pd(a, b, c); }
  static D fnma(D a, D b, D c) { return _mm512_fnmadd_pd(a, b, c); }
  // The masked form: GCC 12 warns of _mm512_roundscale_pd's undefined source.
  static D round(D x) {
    return _mm512_mask_roundscale_pd(x, 0xff, x, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  }
  // k mod 4 = 1, 3 swap sin and cos; 2, 3 negate sin, 1, 2 cos (as 0 − x: zeros stay +0).
  static void place(D sr, D cr, D kb, D& s, D& c) {
    const __m512i k = _mm512_castpd_si512(kb), one = _mm512_set1_epi64(1),
                  two = _mm512_set1_epi64(2);
    const __mmask8 odd = _mm512_test_epi64_mask(k, one);
    const __mmask8 sneg = _mm512_test_epi64_mask(k, two);
    const __mmask8 cneg = _mm512_test_epi64_mask(_mm512_add_epi64(k, one), two);
    const D s1 = _mm512_mask_blend_pd(odd, sr, cr), c1 = _mm512_mask_blend_pd(odd, cr, sr);
    s = _mm512_mask_sub_pd(s1, sneg, _mm512_setzero_pd(), s1);
    c = _mm512_mask_sub_pd(c1, cneg, _mm512_setzero_pd(), c1);
  }
};
}  // namespace

// sin 2πt, cos 2πt: 8 lanes a vector, the tail by masked loads and stores (padded with 0).
void sincos_turns_avx512(const double* t, double* s, double* c, std::size_t n) {
  std::size_t i = 0;
  __m512d so, co;
  for (; i + 8 <= n; i += 8) {
    turns::sincos<V512>(_mm512_loadu_pd(t + i), so, co);
    _mm512_storeu_pd(s + i, so);
    _mm512_storeu_pd(c + i, co);
  }
  if (i == n) return;
  const __mmask8 m = static_cast<__mmask8>((1u << (n - i)) - 1);
  turns::sincos<V512>(_mm512_maskz_loadu_pd(m, t + i), so, co);
  _mm512_mask_storeu_pd(s + i, m, so);
  _mm512_mask_storeu_pd(c + i, m, co);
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
