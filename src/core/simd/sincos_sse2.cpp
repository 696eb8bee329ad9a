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

}  // namespace wrinkle::detail
