#include "wrinkle/bump/displacement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "../core/detail/parallel.hpp"
#include "../core/detail/simd.hpp"
#include "detail/footprints.hpp"
#include "wrinkle/core/error.hpp"

namespace wrinkle::bump {

void Displacement::eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const {
  for (int i = 0; i < n; ++i) out.set(i, eval(u[i], v[i]));
}

DisplacementPtr Displacement::bound_to(const SurfacePtr&) const { return nullptr; }

bool Displacement::evaluates_on(const PackedMesh&) const { return false; }

void Displacement::eval_mesh_chunk(const MeshChunk&, BumpChunk&) const {
  throw Error("displacement '" + type() + "': no evaluation on mesh chunks");
}

void Footprint::unscented_steps(Vec2 (&step)[2]) const {
  step[0] = step[1] = Vec2::Zero();
  const Eigen::Matrix2d S = covariance();
  if (!(S.squaredNorm() > 0)) return;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
  for (int k = 0; k < 2; ++k)
    step[k] = std::sqrt(2 * std::max(es.eigenvalues()[k], 0.0)) * es.eigenvectors().col(k);
}

GradientMoments Displacement::gradient_moments(double u, double v, const Footprint& fp) const {
  Vec2 step[2];
  fp.unscented_steps(step);
  GradientMoments m;
  if (step[0].isZero() && step[1].isZero()) {  // a point: the gradient itself
    const BumpSample b = eval(u, v);
    m.mean = Vec2(b.d_u, b.d_v);
    return m;
  }
  Vec2 g[4];
  for (int j = 0; j < 4; ++j) {
    const Vec2 q = Vec2(u, v) + ((j & 1) ? -1.0 : 1.0) * step[j >> 1];
    const BumpSample b = eval(q.x(), q.y());
    g[j] = Vec2(b.d_u, b.d_v);
  }
  m.mean = (g[0] + g[1] + g[2] + g[3]) / 4;
  for (const Vec2& x : g) m.cov += (x - m.mean) * (x - m.mean).transpose() / 4;
  return m;
}

void Displacement::gradient_moments_chunk(const double* u, const double* v, const Footprint* fp,
                                          int n, MomentsChunk& out) const {
  for (int i = 0; i < n; ++i) out.set(i, gradient_moments(u[i], v[i], fp[i]));
}

WRINKLE_CLONES void footprint_covariances(const Footprint* fp, int n, double* __restrict uu,
                                          double* __restrict uv, double* __restrict vv) {
  static_assert(sizeof(Footprint) == 4 * sizeof(double), "Footprint is two Vec2");
  const double* __restrict f = reinterpret_cast<const double*>(fp);
  for (int i = 0; i < n; ++i) {
    const double xu = f[4 * i], xv = f[4 * i + 1], yu = f[4 * i + 2], yv = f[4 * i + 3];
    constexpr double k = 1.0 / 12;
    uu[i] = (xu * xu + yu * yu) * k, uv[i] = (xu * xv + yu * yv) * k;
    vv[i] = (xv * xv + yv * yv) * k;
  }
}

void Displacement::eval_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                                      BumpChunk& out, MomentsChunk& moments) const {
  eval_chunk(u, v, n, out);
  gradient_moments_chunk(u, v, fp, n, moments);
}

DisplacementPtr bind(const DisplacementPtr& bump, const SurfacePtr& surface) {
  DisplacementPtr b = bump->bound_to(surface);
  return b ? b : bump;
}

void Displacement::eval_batch(std::span<const double> u, std::span<const double> v,
                              std::span<BumpSample> out, const BatchSettings& settings) const {
  if (u.size() != v.size() || u.size() != out.size())
    throw ArgumentError("Displacement::eval_batch: u, v and out must have one size");
  detail::chunked_samples<BumpChunk>(u.data(), v.data(), out.data(), u.size(), kChunk,
                                     thread_count(settings.threads),
                                     [&](const double* cu, const double* cv, int n,
                                         BumpChunk& chunk) { eval_chunk(cu, cv, n, chunk); });
}

}  // namespace wrinkle::bump
