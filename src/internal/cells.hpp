// Internal: lattice and texel indices from doubles without undefined behaviour. A cast of a
// double outside the integer range is UB (UBSan: a marble field of frequency 7.8e119), and the
// plane is defined on all of R², so coordinates far outside [0, 1] are legal input.
#pragma once

#include <algorithm>
#include <cmath>

#include "wrinkle/texture/sampler.hpp"

namespace wrinkle::detail {

/// A whole-number double (a floor) as an integer: exact for |f| < 2^62; beyond, f mod 2^62
/// (fmod is exact), so the low bits that hash a lattice cell (its value mod 256, mod a
/// period, its parity) stay well defined; non-finite → 0.
inline long long lattice_cell(double f) {
  if (std::abs(f) < 0x1p62) return static_cast<long long>(f);
  if (!std::isfinite(f)) return 0;
  return static_cast<long long>(std::fmod(f, 0x1p62));
}

/// A whole-number texel coordinate as an int that wrap_index(· + k, n, wrap) maps like f + k
/// for |k| ≤ 8: f itself while |f| < 2^30, else f mod 2n for the repeating modes (exact) and a
/// point beyond the edge for clamp-to-edge; non-finite → 0.
inline int texel_cell(double f, int n, Wrap wrap) {
  if (std::abs(f) < 0x1p30) return static_cast<int>(f);
  if (!std::isfinite(f)) return 0;
  if (wrap == Wrap::clamp_to_edge) return f > 0 ? n + 8 : -8;
  return static_cast<int>(std::fmod(f, 2.0 * n));
}

}  // namespace wrinkle::detail
