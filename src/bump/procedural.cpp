// Procedural displacements (formulas in include/wrinkle/bump/procedural.hpp).
//
// Gradient noise (Perlin 2002, "Improving noise"): unit gradients g at lattice points, the
// value Σ w(x−i) w(y−j) g_ij·(x−i, y−j) with the quintic fade w(t) = 6t⁵ − 15t⁴ + 10t³
// (C², so the noise has continuous second derivatives), and its exact gradient by the
// product rule, w'(t) = 30 t² (1−t)².
#include "wrinkle/bump/procedural.hpp"

#include <cmath>
#include <numeric>
#include <random>

#include "../core/detail/simd.hpp"
#include "../core/detail/validate.hpp"
#include "detail/gradient_noise.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/simd_math.hpp"
#include "wrinkle/core/types.hpp"

namespace wrinkle::bump {

using detail::num;
using detail::require_finite;
using detail::require_positive;

// --- waves --------------------------------------------------------------------------------
Waves::Waves(double amplitude, double fu, double fv) : a_(amplitude), fu_(fu), fv_(fv) {
  require_finite("amplitude", amplitude);
  require_finite("fu", fu);
  require_finite("fv", fv);
}

BumpSample Waves::eval(double u, double v) const {
  const double wu = kTwoPi * fu_, wv = kTwoPi * fv_;
  const double su = std::sin(wu * u), cu = std::cos(wu * u);
  const double sv = std::sin(wv * v), cv = std::cos(wv * v);
  return {a_ * (su * sv), (a_ * wu) * (cu * sv), (a_ * wv) * (su * cv)};
}

namespace {
WRINKLE_CLONES void waves_chunk(double a, double au, double av, const double* __restrict s,
                                const double* __restrict c, int n, BumpChunk& __restrict out) {
  for (int i = 0; i < n; ++i) {
    out.d[i] = a * (s[i] * s[n + i]);
    out.d_u[i] = au * (c[i] * s[n + i]);
    out.d_v[i] = av * (s[i] * c[n + i]);
  }
}
}  // namespace

void Waves::eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const {
  alignas(64) double ang[2 * kChunk] = {}, s[2 * kChunk],
                             c[2 * kChunk];  // = {}: GCC 12 -Wmaybe-uninitialized
  const double wu = kTwoPi * fu_, wv = kTwoPi * fv_;
  for (int i = 0; i < n; ++i) {
    ang[i] = wu * u[i];
    ang[n + i] = wv * v[i];
  }
  simd::sincos(ang, s, c, static_cast<std::size_t>(2 * n));
  waves_chunk(a_, a_ * wu, a_ * wv, s, c, n, out);
}

// --- gaussian -----------------------------------------------------------------------------
Gaussian::Gaussian(double amplitude, double u0, double v0, double sigma)
    : a_(amplitude), u0_(u0), v0_(v0), sigma_(sigma) {
  require_finite("amplitude", amplitude);
  require_finite("u0", u0);
  require_finite("v0", v0);
  require_positive("sigma", sigma);
}

BumpSample Gaussian::eval(double u, double v) const {
  const double x = u - u0_, y = v - v0_, s2 = sigma_ * sigma_;
  const double d = a_ * std::exp(-(x * x + y * y) / (2 * s2));
  return {d, -d * x / s2, -d * y / s2};
}

// --- noise --------------------------------------------------------------------------------
Noise::Noise(const NoiseParams& p) : params_(p) {
  require_finite("amplitude", p.amplitude);
  require_positive("frequency", p.frequency);
  require_positive("lacunarity", p.lacunarity);
  require_finite("gain", p.gain);
  detail::require_octaves(p.octaves, p.amplitude, p.frequency, p.lacunarity, p.gain);
  detail::make_noise_tables<2>(p.seed, perm_, grad_);
}

BumpSample Noise::lattice_noise(double x, double y, int period) const {
  const detail::NoiseSample<2> n = detail::gradient_noise<2>(perm_, grad_, {x, y}, period);
  return {n.value, n.gradient[0], n.gradient[1]};
}

BumpSample Noise::eval(double u, double v) const {
  BumpSample r;
  double f = params_.frequency, a = params_.amplitude;
  for (int k = 0; k < params_.octaves; ++k) {
    const double rounded = std::round(f);
    const int period = (std::abs(f - rounded) < 1e-9 && rounded >= 1 && rounded <= 256)
                           ? static_cast<int>(rounded)
                           : 0;
    // Per-octave offsets decorrelate the octaves (lattice points never coincide).
    const double ox = 0.3183098861837907 * (k + 1) * 17, oy = 0.6180339887498949 * (k + 1) * 13;
    const BumpSample n = lattice_noise(f * u + ox, f * v + oy, period);
    r.d += a * n.d;
    r.d_u += a * f * n.d_u;
    r.d_v += a * f * n.d_v;
    f *= params_.lacunarity;
    a *= params_.gain;
  }
  return r;
}

// --- constant, sum, scale -----------------------------------------------------------------
Constant::Constant(double value) : value_(value) { require_finite("value", value); }

Sum::Sum(std::vector<DisplacementPtr> terms) : terms_(std::move(terms)) {
  for (std::size_t k = 0; k < terms_.size(); ++k)
    if (!terms_[k]) throw SpecError("terms[" + std::to_string(k) + "]", "is null");
}

BumpSample Sum::eval(double u, double v) const {
  BumpSample r;
  for (const auto& t : terms_) {
    const BumpSample s = t->eval(u, v);
    r.d += s.d, r.d_u += s.d_u, r.d_v += s.d_v;
  }
  return r;
}

void Sum::eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const {
  for (int i = 0; i < n; ++i) out.d[i] = out.d_u[i] = out.d_v[i] = 0;
  BumpChunk t;
  for (const auto& term : terms_) {
    term->eval_chunk(u, v, n, t);
    for (int i = 0; i < n; ++i) out.d[i] += t.d[i], out.d_u[i] += t.d_u[i], out.d_v[i] += t.d_v[i];
  }
}

DisplacementPtr Sum::bound_to(const SurfacePtr& surface) const {
  std::vector<DisplacementPtr> bound;
  bool changed = false;
  for (const auto& t : terms_) {
    DisplacementPtr b = t->bound_to(surface);
    changed |= static_cast<bool>(b);
    bound.push_back(b ? b : t);
  }
  return changed ? std::make_shared<Sum>(std::move(bound)) : nullptr;
}

DisplacementPtr Scaled::bound_to(const SurfacePtr& surface) const {
  DisplacementPtr b = bump_->bound_to(surface);
  return b ? std::make_shared<Scaled>(factor_, b) : nullptr;
}

Scaled::Scaled(double factor, DisplacementPtr bump) : factor_(factor), bump_(std::move(bump)) {
  require_finite("factor", factor);
  if (!bump_) throw SpecError("bump", "is null");
}

BumpSample Scaled::eval(double u, double v) const {
  const BumpSample s = bump_->eval(u, v);
  return {factor_ * s.d, factor_ * s.d_u, factor_ * s.d_v};
}

void Scaled::eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const {
  bump_->eval_chunk(u, v, n, out);
  for (int i = 0; i < n; ++i) out.d[i] *= factor_, out.d_u[i] *= factor_, out.d_v[i] *= factor_;
}

}  // namespace wrinkle::bump
