// bump/detail: gradient noise in D dimensions (Perlin 2002, "Improving noise"), the one
// implementation behind the 2-D noise bump (bump/procedural.cpp) and the 3-D solid textures
// (texture/solid.cpp). docs/MATH.md has the formulas:
//   n(x) = Σ_corners c  W_c(f) · g_c · (f − c),   W_c(f) = Π_a w(f_a, c_a),
//   w(t, 1) = s(t), w(t, 0) = 1 − s(t),   s(t) = 6t⁵ − 15t⁴ + 10t³ (C², so n is C²),
//   ∂n/∂x_a = Σ_c W_c g_{c,a} + (g_c · (f − c)) ∂W_c/∂f_a,   s'(t) = 30 t² (t − 1)²,
// with f = x − ⌊x⌋, unit gradients g_c chosen by a seeded permutation of 256 lattice hashes.
// The arithmetic is in one fixed order (corners with axis 0 fastest, products left to right),
// so the 2-D and 3-D results are those of the two implementations this one replaced, bit for bit
// (but for |x| ≥ 2^53, where the old 2-D noise took the cell after ⌊x⌋ as ⌊x⌋ + 1 in doubles,
// which rounds back to ⌊x⌋; the integer c + 1 is taken here, as the 3-D noise did).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>
#include <utility>

#include "lattice.hpp"

namespace wrinkle::detail {

// The tables of a D-dimensional gradient noise, kept by value by their owners (the noise bump,
// a solid field): 512 lattice hashes (a permutation of 0 … 255, twice) and 256 unit gradients.

template <int D>
struct NoiseSample {
  double value = 0;
  std::array<double, D> gradient{};
};

/// The tables for `seed`: the permutation (Fisher–Yates with our own index draw: std::shuffle's
/// sequence is not portable), then the gradients (portable_unit_vector: no cos/sin, whose last
/// bits differ between libms), from one std::mt19937.
template <int D>
void make_noise_tables(std::uint32_t seed, std::array<std::uint8_t, 512>& perm,
                       std::array<std::array<double, D>, 256>& grad) {
  std::mt19937 rng(seed);
  std::array<std::uint8_t, 256> p{};
  std::iota(p.begin(), p.end(), std::uint8_t{0});
  for (std::size_t i = 255; i > 0; --i) std::swap(p[i], p[rng() % (i + 1)]);
  for (std::size_t i = 0; i < 512; ++i) perm[i] = p[i & 255];
  for (auto& g : grad) g = portable_unit_vector<D>(rng);
}

inline double noise_fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
inline double noise_dfade(double t) { return 30 * t * t * (t - 1) * (t - 1); }

/// n(x) and its gradient. `period` > 0 wraps the lattice cells modulo it on every axis (a noise
/// that tiles with that period).
template <int D>
[[gnu::always_inline]] inline NoiseSample<D> gradient_noise(
    const std::array<std::uint8_t, 512>& perm, const std::array<std::array<double, D>, 256>& grad,
    const std::array<double, D>& x, int period = 0) {
  double f[D], w[D][2], dw[D][2];
  std::size_t cell[D][2];
#pragma GCC unroll 8
  for (int a = 0; a < D; ++a) {
    const double f0 = std::floor(x[a]);
    f[a] = x[a] - f0;
    w[a][1] = noise_fade(f[a]), w[a][0] = 1 - w[a][1];
    dw[a][1] = noise_dfade(f[a]), dw[a][0] = -dw[a][1];
    long long c0 = lattice_cell(f0), c1 = c0 + 1;
    if (period > 0) {  // c mod period in [0, period), and c + 1 mod period from it
      c0 = ((c0 % period) + period) % period;
      c1 = c0 + 1 == period ? 0 : c0 + 1;
    }
    cell[a][0] = static_cast<std::size_t>(c0 & 255),
    cell[a][1] = static_cast<std::size_t>(c1 & 255);
  }
  NoiseSample<D> r;
  // One corner; `corner` is a compile-time constant, so every index below is one too.
  const auto add_corner = [&]<int corner>() {
    constexpr auto bit = [](int a) { return (corner >> a) & 1; };
    std::size_t h = perm[cell[0][bit(0)]];
#pragma GCC unroll 8
    for (int a = 1; a < D; ++a) h = perm[h + cell[a][bit(a)]];
    const std::array<double, D>& g = grad[h];
    double dot = g[0] * (f[0] - bit(0)), W = w[0][bit(0)];
#pragma GCC unroll 8
    for (int a = 1; a < D; ++a) dot += g[a] * (f[a] - bit(a)), W *= w[a][bit(a)];
    r.value += W * dot;
#pragma GCC unroll 8
    for (int a = 0; a < D; ++a) {
      double dW = a == 0 ? dw[0][bit(0)] : w[0][bit(0)];
#pragma GCC unroll 8
      for (int e = 1; e < D; ++e) dW *= e == a ? dw[e][bit(e)] : w[e][bit(e)];
      r.gradient[a] += W * g[a] + dot * dW;
    }
  };
  // Corners in order, axis 0 fastest.
  [&]<int... C>(std::integer_sequence<int, C...>) { (add_corner.template operator()<C>(), ...); }
  (std::make_integer_sequence<int, (1 << D)>{});
  return r;
}

inline double noise_ddfade(double t) { return 60 * t * (t - 1) * (2 * t - 1); }

/// 2-D noise with its gradient and Hessian (the second derivatives of the same sum:
/// ∂²n/∂x_a∂x_b = Σ_c ∂W_c/∂f_b g_{c,a} + ∂W_c/∂f_a g_{c,b} + (g_c · (f − c)) ∂²W_c/∂f_a∂f_b).
/// Value and gradient round as gradient_noise<2>'s do not necessarily: for filtering only.
struct NoiseHessian2 {
  double value = 0, gx = 0, gy = 0, hxx = 0, hxy = 0, hyy = 0;
};
inline NoiseHessian2 gradient_noise_hessian(const std::array<std::uint8_t, 512>& perm,
                                            const std::array<std::array<double, 2>, 256>& grad,
                                            double x, double y, int period = 0) {
  const double X[2] = {x, y};
  double f[2], w[2][2], dw[2][2], ddw[2][2];
  std::size_t cell[2][2];
  for (int a = 0; a < 2; ++a) {
    const double f0 = std::floor(X[a]);
    f[a] = X[a] - f0;
    w[a][1] = noise_fade(f[a]), w[a][0] = 1 - w[a][1];
    dw[a][1] = noise_dfade(f[a]), dw[a][0] = -dw[a][1];
    ddw[a][1] = noise_ddfade(f[a]), ddw[a][0] = -ddw[a][1];
    long long c0 = lattice_cell(f0), c1 = c0 + 1;
    if (period > 0) {
      c0 = ((c0 % period) + period) % period;
      c1 = c0 + 1 == period ? 0 : c0 + 1;
    }
    cell[a][0] = static_cast<std::size_t>(c0 & 255),
    cell[a][1] = static_cast<std::size_t>(c1 & 255);
  }
  NoiseHessian2 r;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const std::array<double, 2>& g = grad[perm[perm[cell[0][i]] + cell[1][j]]];
      const double dot = g[0] * (f[0] - i) + g[1] * (f[1] - j);
      const double W = w[0][i] * w[1][j], Wx = dw[0][i] * w[1][j], Wy = w[0][i] * dw[1][j];
      r.value += W * dot;
      r.gx += W * g[0] + dot * Wx;
      r.gy += W * g[1] + dot * Wy;
      r.hxx += 2 * Wx * g[0] + dot * ddw[0][i] * w[1][j];
      r.hxy += Wy * g[0] + Wx * g[1] + dot * dw[0][i] * dw[1][j];
      r.hyy += 2 * Wy * g[1] + dot * w[0][i] * ddw[1][j];
    }
  return r;
}

}  // namespace wrinkle::detail
