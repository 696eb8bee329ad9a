// Surface base: chunk conversion, batch evaluation, and frames with limits at degenerate
// points.
//
// Limits at degenerate points (J = 0): the frame is evaluated at two interior points
// (u, v + s η) and (u, v + 2 s η), η = 1e-6 × (v extent), s pointing into the domain, and
// combined by Richardson extrapolation 2 f(η) − f(2η), which cancels the O(η) term: the
// result is the one-sided limit up to O(η²) ≈ 1e-12. If v gives no non-degenerate
// neighbor (a collapsed u edge), the same is done along u.
#include "wrinkle/surface/surface.hpp"

#include <stdexcept>

#include "../core/detail/parallel.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/threads.hpp"
#include "wrinkle/surface/frame.hpp"

namespace wrinkle::surface {

void SampleChunk::set(int i, const SurfaceSample& s) {
  for (int c = 0; c < 3; ++c) {
    p[c][i] = s.p[c];
    p_u[c][i] = s.p_u[c];
    p_v[c][i] = s.p_v[c];
    p_uu[c][i] = s.p_uu[c];
    p_uv[c][i] = s.p_uv[c];
    p_vv[c][i] = s.p_vv[c];
  }
}

SurfaceSample SampleChunk::get(int i) const {
  SurfaceSample s;
  for (int c = 0; c < 3; ++c) {
    s.p[c] = p[c][i];
    s.p_u[c] = p_u[c][i];
    s.p_v[c] = p_v[c][i];
    s.p_uu[c] = p_uu[c][i];
    s.p_uv[c] = p_uv[c][i];
    s.p_vv[c] = p_vv[c][i];
  }
  return s;
}

void Surface::eval_chunk(const double* u, const double* v, int n, SampleChunk& out) const {
  for (int i = 0; i < n; ++i) out.set(i, eval(u[i], v[i]));
}

void Surface::eval_batch(std::span<const double> u, std::span<const double> v,
                         std::span<SurfaceSample> out, const BatchSettings& settings) const {
  if (u.size() != v.size() || u.size() != out.size())
    throw ArgumentError("Surface::eval_batch: u, v and out must have one size");
  detail::chunked_samples<SampleChunk>(u.data(), v.data(), out.data(), u.size(), kChunk,
                                       thread_count(settings.threads),
                                       [&](const double* cu, const double* cv, int n,
                                           SampleChunk& chunk) { eval_chunk(cu, cv, n, chunk); });
}

Vec2 Surface::nudge_inward(double u, double v, double step, bool along_u) const {
  const Domain d = domain();
  if (along_u) {
    const double h = step * d.u_extent();
    return {u < 0.5 * (d.u0 + d.u1) ? u + h : u - h, v};
  }
  const double h = step * d.v_extent();
  return {u, v < 0.5 * (d.v0 + d.v1) ? v + h : v - h};
}

namespace {
inline constexpr double kLimitStep = 1e-6;

SurfaceFrame richardson(const SurfaceFrame& a, const SurfaceFrame& b, const SurfaceFrame& at) {
  // a at η, b at 2η: limit ≈ 2a − b. Fundamental-form fields stay those of the point itself.
  SurfaceFrame f = at;
  f.n = (2.0 * a.n - b.n).normalized();
  f.L = 2 * a.L - b.L;
  f.M = 2 * a.M - b.M;
  f.N = 2 * a.N - b.N;
  f.n_u = 2.0 * a.n_u - b.n_u;
  f.n_v = 2.0 * a.n_v - b.n_v;
  f.K = 2 * a.K - b.K;
  f.H = 2 * a.H - b.H;
  f.k1 = 2 * a.k1 - b.k1;
  f.k2 = 2 * a.k2 - b.k2;
  // Principal directions are not smooth at umbilics (the sphere's poles): take the
  // nearest sample's, projected into the limit tangent plane.
  f.dir1 = (a.dir1 - f.n * f.n.dot(a.dir1)).normalized();
  f.dir2 = f.n.cross(f.dir1);
  f.degenerate = true;
  return f;
}
}  // namespace

std::optional<UVSample> Surface::texture_coordinates(double, double) const { return std::nullopt; }

std::optional<TangentSpace> Surface::tangent_space(double, double) const { return std::nullopt; }

ShadingSample Surface::shading(double u, double v) const {
  const SurfaceFrame f = frame(u, v);
  return {f.n, f.n_u, f.n_v};
}

void Surface::shading_chunk(const double* u, const double* v, int n, ShadingChunk& out) const {
  for (int i = 0; i < n; ++i) {
    const ShadingSample s = shading(u[i], v[i]);
    for (int c = 0; c < 3; ++c)
      out.n[c][i] = s.n[c], out.n_u[c][i] = s.n_u[c], out.n_v[c][i] = s.n_v[c];
  }
}

SurfaceFrame Surface::frame(double u, double v) const {
  // A shaded surface has a normal wherever it has a shading normal; J ≈ 0 (a triangle of
  // zero area) is only flagged.
  if (shaded()) return compute_frame(eval(u, v), shading(u, v));
  SurfaceFrame f = compute_frame(eval(u, v));
  if (!f.degenerate) return f;
  for (const bool along_u : {false, true}) {
    const Vec2 a = nudge_inward(u, v, kLimitStep, along_u);
    const Vec2 b = nudge_inward(u, v, 2 * kLimitStep, along_u);
    const SurfaceFrame fa = compute_frame(eval(a.x(), a.y()));
    const SurfaceFrame fb = compute_frame(eval(b.x(), b.y()));
    if (!fa.degenerate && !fb.degenerate) return richardson(fa, fb, f);
  }
  return f;  // degenerate in every direction: keep the Taylor-limit normal
}

}  // namespace wrinkle::surface
