// Procedural displacements (formulas in include/wrinkle/bump/procedural.hpp).
//
// Gradient noise (Perlin 2002, "Improving noise"): unit gradients g at lattice points, the
// value Σ w(x−i) w(y−j) g_ij·(x−i, y−j) with the quintic fade w(t) = 6t⁵ − 15t⁴ + 10t³
// (C², so the noise has continuous second derivatives), and its exact gradient by the
// product rule, w'(t) = 30 t² (1−t)².
#include "wrinkle/bump/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "../core/detail/simd.hpp"
#include "../core/detail/validate.hpp"
#include "detail/footprints.hpp"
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

namespace {
// A wave's phase f x in turns: sin 2πfx and cos 2πfx come from simd::sincos_turns, whose
// reduction is exact, so the phase rounds once and the wave repeats exactly from one whole
// cycle to the next (and the batch paths take no slow path at large angles).
// ph[i] = fu u[i], ph[n + i] = fv v[i].
void wave_phases(double fu, double fv, const double* __restrict u, const double* __restrict v,
                 int n, double* __restrict ph) {
  for (int i = 0; i < n; ++i) ph[i] = fu * u[i], ph[n + i] = fv * v[i];
}
}  // namespace

BumpSample Waves::eval(double u, double v) const {
  const double wu = kTwoPi * fu_, wv = kTwoPi * fv_;
  const double ph[2] = {fu_ * u, fv_ * v};  // as wave_phases and eval_chunk: the same bits
  double s[2], c[2];
  simd::sincos_turns(ph, s, c, 2);
  const double su = s[0], cu = c[0], sv = s[1], cv = c[1];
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
  alignas(64) double ph[2 * kChunk], s[2 * kChunk], c[2 * kChunk];
  const double wu = kTwoPi * fu_, wv = kTwoPi * fv_;
  wave_phases(fu_, fv_, u, v, n, ph);
  simd::sincos_turns(ph, s, c, static_cast<std::size_t>(2 * n));
  waves_chunk(a_, a_ * wu, a_ * wv, s, c, n, out);
}

namespace {
// The moments of a sin(αu) sin(βv) over Gaussian footprints (docs/MATH.md §5.2): with
// P = αu + βv, M = αu − βv the gradient is d_u = (aα/2)(sin P − sin M), d_v = (aβ/2)(sin P + sin M),
// and E[sin(k·x)] = sin(k·c) e^(−½ kᵀΣk), E[cos(k·x)] = cos(k·c) e^(−½ kᵀΣk). From sin and cos
// of αu and βv (s, c: n of each) and the factors ea = e^(−½α²Σuu), eb = e^(−½β²Σvv),
// ec = e^(−αβΣuv) (x: n of each).
WRINKLE_CLONES void waves_moments_kernel(double a, double al, double be, int n,
                                         const double* __restrict s, const double* __restrict c,
                                         const double* __restrict x, MomentsChunk& __restrict out) {
  for (int i = 0; i < n; ++i) {
    const double su = s[i], cu = c[i], sv = s[n + i], cv = c[n + i];
    const double ea = x[i], eb = x[n + i], ec = x[2 * n + i];
    const double Ap = ea * eb * ec, Am = ea * eb / ec;  // the attenuations of (α, ±β)
    const double Ap4 = (Ap * Ap) * (Ap * Ap), Am4 = (Am * Am) * (Am * Am);
    const double ea4 = (ea * ea) * (ea * ea), eb4 = (eb * eb) * (eb * eb);
    const double sP = su * cv + cu * sv, sM = su * cv - cu * sv;
    const double c2P = Ap4 * (1 - 2 * sP * sP), c2M = Am4 * (1 - 2 * sM * sM);
    const double c2u = ea4 * (1 - 2 * su * su), c2v = eb4 * (1 - 2 * sv * sv);
    const double mu = 0.5 * a * al * (Ap * sP - Am * sM), mv = 0.5 * a * be * (Ap * sP + Am * sM);
    // E[sin²P] = ½(1 − E cos 2P); E[sin P sin M] = ½(E cos 2βv − E cos 2αu).
    const double uu = 0.25 * a * a * al * al * (1 - 0.5 * c2P - 0.5 * c2M - (c2v - c2u));
    const double vv = 0.25 * a * a * be * be * (1 - 0.5 * c2P - 0.5 * c2M + (c2v - c2u));
    const double uv = 0.125 * a * a * al * be * (c2M - c2P);
    // E[g gᵀ] − mean meanᵀ cancels at small footprints: kept positive semidefinite.
    // (Plain selects: GCC keeps std::min/max as branches and would not vectorize the loop.)
    const double xuu = uu - mu * mu, xvv = vv - mv * mv, xuv = uv - mu * mv;
    const double cuu = xuu > 0 ? xuu : 0.0, cvv = xvv > 0 ? xvv : 0.0;
    const double lim = std::sqrt(cuu * cvv);
    out.mean_u[i] = mu, out.mean_v[i] = mv, out.c_uu[i] = cuu, out.c_vv[i] = cvv;
    out.c_uv[i] = xuv < -lim ? -lim : xuv > lim ? lim : xuv;
    out.length[i] = std::numeric_limits<double>::quiet_NaN();
  }
}
}  // namespace

void Waves::gradient_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                                   MomentsChunk& out) const {
  moments(u, v, fp, n, nullptr, out);
}

void Waves::eval_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                               BumpChunk& out, MomentsChunk& moments_out) const {
  moments(u, v, fp, n, &out, moments_out);
}

// The moments and, when `samples` is given, the samples from the same sines (the angles and
// sincos of eval_chunk, so they are bit-identical to it).
void Waves::moments(const double* u, const double* v, const Footprint* fp, int n,
                    BumpChunk* samples, MomentsChunk& out) const {
  alignas(64) double ph[2 * kChunk], s[2 * kChunk], c[2 * kChunk],
      ex[3 * kChunk] = {}, x[3 * kChunk], suu[kChunk] = {}, suv[kChunk] = {}, svv[kChunk] = {};
  const double al = kTwoPi * fu_, be = kTwoPi * fv_;
  footprint_covariances(fp, n, suu, suv, svv);
  const double kuu = -0.5 * al * al, kvv = -0.5 * be * be, kuv = -al * be;
  wave_phases(fu_, fv_, u, v, n, ph);
  for (int i = 0; i < n; ++i) {
    ex[i] = kuu * suu[i], ex[n + i] = kvv * svv[i], ex[2 * n + i] = kuv * suv[i];
  }
  simd::sincos_turns(ph, s, c, static_cast<std::size_t>(2 * n));
  simd::exp(ex, x, static_cast<std::size_t>(3 * n));
  waves_moments_kernel(a_, al, be, n, s, c, x, out);
  if (samples) waves_chunk(a_, a_ * al, a_ * be, s, c, n, *samples);
}

GradientMoments Waves::gradient_moments(double u, double v, const Footprint& fp) const {
  MomentsChunk m;
  gradient_moments_chunk(&u, &v, &fp, 1, m);
  GradientMoments r;
  r.mean = Vec2(m.mean_u[0], m.mean_v[0]);
  r.cov << m.c_uu[0], m.c_uv[0], m.c_uv[0], m.c_vv[0];
  return r;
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
Noise::Noise(const NoiseParams& p)
    : params_(p),
      stats_(std::make_shared<OctaveStatistics>()),
      stats_once_(std::make_shared<std::once_flag>()) {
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

BumpSample Noise::octave(int k, double f, double u, double v) const {
  const double rounded = std::round(f);
  const int period = (std::abs(f - rounded) < 1e-9 && rounded >= 1 && rounded <= 256)
                         ? static_cast<int>(rounded)
                         : 0;
  // Per-octave offsets decorrelate the octaves (lattice points never coincide).
  const double ox = 0.3183098861837907 * (k + 1) * 17, oy = 0.6180339887498949 * (k + 1) * 13;
  return lattice_noise(f * u + ox, f * v + oy, period);
}

BumpSample Noise::eval(double u, double v) const {
  BumpSample r;
  double f = params_.frequency, a = params_.amplitude;
  for (int k = 0; k < params_.octaves; ++k) {
    const BumpSample n = octave(k, f, u, v);
    r.d += a * n.d;
    r.d_u += a * f * n.d_u;
    r.d_v += a * f * n.d_v;
    f *= params_.lacunarity;
    a *= params_.gain;
  }
  return r;
}

const Noise::OctaveStatistics& Noise::statistics() const {
  std::call_once(*stats_once_, [&] {
    // Over 24 × 24 lattice cells, 8 × 8 points a cell: E|∇N|² and E‖∇∇N‖².
    constexpr int cells = 24, per = 8;
    double g2 = 0, h2 = 0;
    for (int j = 0; j < cells * per; ++j)
      for (int i = 0; i < cells * per; ++i) {
        const detail::NoiseHessian2 n = detail::gradient_noise_hessian(
            perm_, grad_, (i + 0.5) / per + 0.137, (j + 0.5) / per + 0.291);
        g2 += n.gx * n.gx + n.gy * n.gy;
        h2 += n.hxx * n.hxx + 2 * n.hxy * n.hxy + n.hyy * n.hyy;
      }
    stats_->gradient2 = g2 / (cells * per * cells * per);
    stats_->kappa = h2 / g2;
  });
  return *stats_;
}

GradientMoments Noise::gradient_moments(double u, double v, const Footprint& fp) const {
  const OctaveStatistics& st = statistics();
  const Eigen::Matrix2d S = fp.covariance();
  const double t = 0.5 * S.trace();  // per axis, in (u, v) units
  Vec2 step[2];                      // the unscented points of the footprint
  fp.unscented_steps(step);
  // An octave fades out of the points (w = exp(−κ t_k / 32)) and into its stationary variance
  // once the footprint spans several of its cells (t_k = t f², in cells²): the points would
  // alias it there. 32 measured best on the noise sphere of test_specular_aa (RMSE at shininess
  // 64: 0.0166, 0.0092, 0.0081, 0.0082 for 2, 8, 32 and no fading).
  constexpr double C = 32;
  GradientMoments r;
  Vec2 g[4] = {Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
  double var = 0;
  double f = params_.frequency, a = params_.amplitude;
  for (int k = 0; k < params_.octaves; ++k) {
    const double w = std::exp(-st.kappa * t * f * f / C);
    var += (1 - w * w) * 0.5 * a * a * f * f * st.gradient2;  // the stationary variance per axis
    if (w > 1e-6)
      for (int j = 0; j < 4; ++j) {
        const Vec2 q = Vec2(u, v) + ((j & 1) ? -1.0 : 1.0) * step[j >> 1];
        const BumpSample n = octave(k, f, q.x(), q.y());
        g[j] += w * a * f * Vec2(n.d_u, n.d_v);
      }
    f *= params_.lacunarity;
    a *= params_.gain;
  }
  r.mean = (g[0] + g[1] + g[2] + g[3]) / 4;
  for (const Vec2& x : g) r.cov += (x - r.mean) * (x - r.mean).transpose() / 4;
  r.cov += var * Eigen::Matrix2d::Identity();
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

GradientMoments Sum::gradient_moments(double u, double v, const Footprint& fp) const {
  GradientMoments r;
  for (const auto& t : terms_) {
    const GradientMoments m = t->gradient_moments(u, v, fp);
    r.mean += m.mean, r.cov += m.cov;
  }
  return r;
}

namespace {
void clear(MomentsChunk& out, int n) {
  for (int i = 0; i < n; ++i)
    out.mean_u[i] = out.mean_v[i] = out.c_uu[i] = out.c_uv[i] = out.c_vv[i] = 0,
    out.length[i] = std::numeric_limits<double>::quiet_NaN();
}
void add(MomentsChunk& out, const MomentsChunk& t, int n) {
  for (int i = 0; i < n; ++i)
    out.mean_u[i] += t.mean_u[i], out.mean_v[i] += t.mean_v[i], out.c_uu[i] += t.c_uu[i],
        out.c_uv[i] += t.c_uv[i], out.c_vv[i] += t.c_vv[i];
}
void clear(BumpChunk& out, int n) {
  for (int i = 0; i < n; ++i) out.d[i] = out.d_u[i] = out.d_v[i] = 0;
}
void add(BumpChunk& out, const BumpChunk& t, int n) {
  for (int i = 0; i < n; ++i) out.d[i] += t.d[i], out.d_u[i] += t.d_u[i], out.d_v[i] += t.d_v[i];
}
}  // namespace

void Sum::eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const {
  clear(out, n);
  BumpChunk t;
  for (const auto& term : terms_) {
    term->eval_chunk(u, v, n, t);
    add(out, t, n);
  }
}

void Sum::gradient_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                                 MomentsChunk& out) const {
  clear(out, n);
  MomentsChunk t;
  for (const auto& term : terms_) {
    term->gradient_moments_chunk(u, v, fp, n, t);
    add(out, t, n);
  }
}

void Sum::eval_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                             BumpChunk& out, MomentsChunk& moments) const {
  clear(out, n), clear(moments, n);
  BumpChunk t;
  MomentsChunk tm;
  for (const auto& term : terms_) {
    term->eval_moments_chunk(u, v, fp, n, t, tm);
    add(out, t, n), add(moments, tm, n);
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

GradientMoments Scaled::gradient_moments(double u, double v, const Footprint& fp) const {
  GradientMoments m = bump_->gradient_moments(u, v, fp);
  m.mean *= factor_, m.cov *= factor_ * factor_;
  return m;
}

namespace {
void scale(double f, BumpChunk& out, int n) {
  for (int i = 0; i < n; ++i) out.d[i] *= f, out.d_u[i] *= f, out.d_v[i] *= f;
}
void scale(double f, MomentsChunk& out, int n) {
  const double f2 = f * f;
  for (int i = 0; i < n; ++i)
    out.mean_u[i] *= f, out.mean_v[i] *= f, out.c_uu[i] *= f2, out.c_uv[i] *= f2, out.c_vv[i] *= f2;
}
}  // namespace

void Scaled::gradient_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                                    MomentsChunk& out) const {
  bump_->gradient_moments_chunk(u, v, fp, n, out);
  scale(factor_, out, n);
}

void Scaled::eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const {
  bump_->eval_chunk(u, v, n, out);
  scale(factor_, out, n);
}

void Scaled::eval_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                                BumpChunk& out, MomentsChunk& moments) const {
  bump_->eval_moments_chunk(u, v, fp, n, out, moments);
  scale(factor_, out, n), scale(factor_, moments, n);
}

}  // namespace wrinkle::bump
