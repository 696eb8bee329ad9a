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

}  // namespace wrinkle::detail
