// bump/detail: the covariances of a chunk of footprints in structure-of-arrays layout, as
// Footprint::covariance computes them (the same operations, so the same bits), vectorized.
#pragma once

#include "wrinkle/bump/displacement.hpp"

namespace wrinkle::bump {

/// Σ = (a_x a_xᵀ + a_y a_yᵀ)/12 of fp[0, n): its uu, uv and vv entries (bump/displacement.cpp).
void footprint_covariances(const Footprint* fp, int n, double* uu, double* uv, double* vv);

}  // namespace wrinkle::bump
