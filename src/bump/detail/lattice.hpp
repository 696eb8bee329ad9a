// bump/detail: lattice indices from doubles without undefined behavior, and portable random
// unit vectors, for the gradient-noise tables (bump/procedural.cpp; texture/solid.cpp above).
// A cast of a double outside the integer range is UB (UBSan: a marble field of frequency
// 7.8e119), and the plane is defined on all of R², so coordinates far outside [0, 1] are legal.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>

namespace wrinkle::detail {

/// A whole-number double (a floor) as an integer: exact for |f| < 2^62; beyond, f mod 2^62
/// (fmod is exact), so the low bits that hash a lattice cell (its value mod 256, mod a
/// period, its parity) stay well defined; non-finite → 0.
inline long long lattice_cell(double f) {
  if (std::abs(f) < 0x1p62) return static_cast<long long>(f);
  if (!std::isfinite(f)) return 0;
  return static_cast<long long>(std::fmod(f, 0x1p62));
}

/// A random unit vector in D dimensions that is the same with every standard library and
/// libm: std::mt19937's sequence is fixed by the standard, while the distributions
/// (std::normal_distribution, std::uniform_real_distribution) and std::cos/std::sin are not.
/// Rejection sampling in the cube [−1, 1]^D: each coordinate is 2k/2³² − 1 for a 32-bit draw k
/// (exact in a double), points outside the unit ball or within 0.1 of its center are drawn
/// again, and the kept point is divided by its length — only +, ×, ÷ and √, which IEEE 754
/// rounds the same everywhere (the library builds with -ffp-contract=off). Isotropic.
template <int D>
std::array<double, D> portable_unit_vector(std::mt19937& rng) {
  while (true) {
    std::array<double, D> x{};
    double r2 = 0;
    for (int k = 0; k < D; ++k) {
      x[static_cast<std::size_t>(k)] = static_cast<double>(rng()) * 0x1p-31 - 1.0;
      r2 += x[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(k)];
    }
    if (r2 > 1.0 || r2 < 0.01) continue;
    const double r = std::sqrt(r2);
    for (double& c : x) c /= r;
    return x;
  }
}

}  // namespace wrinkle::detail
