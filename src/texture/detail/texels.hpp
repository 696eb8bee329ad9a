// texture/detail: texel indices from doubles without undefined behavior (a cast of a double
// outside the int range is UB; far texture coordinates are legal input).
#pragma once

#include <cmath>

#include "wrinkle/texture/sampler.hpp"

namespace wrinkle::detail {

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
