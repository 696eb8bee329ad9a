// wrinkle/core/simd_math.hpp — vectorized elementary functions over arrays.
//
// sincos, sincos_turns, exp, pow and powr over arrays, dispatched at run time to AVX-512, AVX2
// or SSE2 kernels, so that a portable build still runs the widest vectors the CPU has: SLEEF's
// (Sleef_sincosd*_u10: at most 1 ulp of error, the same bound as a good libm), and our own for
// sincos_turns. Used by the batch paths.
#pragma once

#include <cstddef>

namespace wrinkle {
inline namespace core {
namespace simd {

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n (≤ 1 ulp).
void sincos(const double* x, double* s, double* c, std::size_t n);

/// s[i] = sin(2π t[i]), c[i] = cos(2π t[i]) for i < n: angles in turns (≤ 1 ulp with AVX2 or
/// AVX-512, where the two give the same bits; about 1 ulp, 1.01 measured, on older CPUs). The
/// reduction to a quarter turn is exact at every magnitude, so whole turns repeat to the bit,
/// quarter turns give exact 0 and ±1 (sin(2π · 0.5) is 0, where std::sin(2π) is −2.4e−16), and
/// nothing is lost to rounding 2π t first. 1.6× faster than sincos on this library's AVX-512
/// machine. NaN and ±∞ give NaN.
void sincos_turns(const double* t, double* s, double* c, std::size_t n);

/// out[i] = exp(x[i]) for i < n (≤ 1 ulp; SLEEF's Sleef_expd*_u10).
void exp(const double* x, double* out, std::size_t n);

/// out[i] = pow(x[i], y[i]) for i < n (≤ 1 ulp; SLEEF's Sleef_powd*_u10).
void pow(const double* x, const double* y, double* out, std::size_t n);

/// out[i] = x[i]^y[i] as exp(y[i] · log x[i]) for x[i] ≥ 0 and y[i] > 0 or x[i] > 0 (IEEE
/// 754's powr; NaN at 0⁰): SLEEF's 3.5-ulp log and 1-ulp exp, so the relative error is at most
/// about (2 + 3.5 |y ln x|) ulp. About 2× faster than pow where that suffices (a lobe's power).
void powr(const double* x, const double* y, double* out, std::size_t n);

/// The instruction set the dispatcher chose: "avx512f", "avx2" or "sse2".
const char* sincos_isa();

}  // namespace simd
}  // namespace core
}  // namespace wrinkle
