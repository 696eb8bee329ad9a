// The per-instruction-set kernels (sincos, sincos_turns, exp, pow, powr) of core/simd_math.cpp. Each lives in its own
// translation unit compiled for its instruction set (-mavx2 -mfma, -mavx512f), so that SLEEF's
// header declares its entry points and every compiler passes the vectors in registers as the
// library expects. (A target attribute on a declaration is not enough: clang 14 then passes
// an __m512d argument in memory, and SLEEF read garbage.) The files include nothing but
// <cstddef>, <cmath>, sleef.h and turns_kernel.hpp, whose one template each file instantiates
// with a type of its own unnamed namespace: no inline function with external linkage is
// compiled there, so none can stand in for another file's copy on a machine without the
// instruction set.
#pragma once

#include <cstddef>

namespace wrinkle::detail {

void sincos_sse2(const double* x, double* s, double* c, std::size_t n);
void sincos_avx2(const double* x, double* s, double* c, std::size_t n);
void sincos_avx512(const double* x, double* s, double* c, std::size_t n);
void sincos_turns_sse2(const double* t, double* s, double* c, std::size_t n);
void sincos_turns_avx2(const double* t, double* s, double* c, std::size_t n);
void sincos_turns_avx512(const double* t, double* s, double* c, std::size_t n);
void exp_sse2(const double* x, double* out, std::size_t n);
void exp_avx2(const double* x, double* out, std::size_t n);
void exp_avx512(const double* x, double* out, std::size_t n);
void pow_sse2(const double* x, const double* y, double* out, std::size_t n);
void pow_avx2(const double* x, const double* y, double* out, std::size_t n);
void pow_avx512(const double* x, const double* y, double* out, std::size_t n);
void powr_sse2(const double* x, const double* y, double* out, std::size_t n);
void powr_avx2(const double* x, const double* y, double* out, std::size_t n);
void powr_avx512(const double* x, const double* y, double* out, std::size_t n);

}  // namespace wrinkle::detail
