// Displaced normals: scalar and batch paths over the kernels of src/bump/detail/normal_kernels.hpp.
// Derivations and conventions: include/wrinkle/bump/normals.hpp and docs/MATH.md §3.
#include "wrinkle/bump/normals.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>

#include "../core/detail/parallel.hpp"
#include "../core/detail/simd.hpp"
#include "../core/detail/validate.hpp"
#include "detail/batch.hpp"
#include "detail/normal_kernels.hpp"
#include "wrinkle/core/error.hpp"

namespace wrinkle::bump {

using kernel::D3;

NormalMethod parse_normal_method(std::string_view name) {
  if (const std::optional<NormalMethod> m = kNormalMethodNames.find(name)) return *m;
  throw SpecError("method", "unknown normal method '" + std::string(name) + "' (expected " +
                                kNormalMethodNames.list() + ")");
}

namespace {

kernel::Frame to_kernel(const SurfaceFrame& f) {
  using kernel::d3;
  return {d3(f.n), d3(f.n_u), d3(f.n_v), f.J, f.E, f.F, f.G, f.L, f.M, f.N, f.degenerate};
}

// The exact normal, or the first-order one where the displaced surface itself is singular
// (p'_u × p'_v = 0: no exact normal exists there).
D3 exact_or_first_order(const kernel::Frame& f, D3 pu, D3 pv, const BumpSample& b) {
  bool ok;
  const D3 m = kernel::exact(f, pu, pv, b.d, b.d_u, b.d_v, ok);
  return ok ? m : kernel::first_order(f, pu, pv, b.d_u, b.d_v);
}

// The analytic methods on one non-degenerate point.
D3 analytic_normal(NormalMethod m, const kernel::Frame& f, D3 pu, D3 pv, const BumpSample& b) {
  switch (m) {
    case NormalMethod::exact:
      return exact_or_first_order(f, pu, pv, b);
    case NormalMethod::first_order:
      return kernel::first_order(f, pu, pv, b.d_u, b.d_v);
    case NormalMethod::surface_gradient:
      return kernel::surface_gradient_normal(f, pu, pv, b.d_u, b.d_v);
    case NormalMethod::course_printed:
      return kernel::course_printed(f, pu, pv, b.d_u, b.d_v);
    case NormalMethod::none:
      return f.n;
    case NormalMethod::finite_difference:
      break;
  }
  throw ArgumentError("analytic_normal: finite differences are not analytic");
}

inline constexpr double kLimitStep = 1e-6;

// The kernel frame of a sample of `surface` at (u, v): the shading normal's on a shaded
// surface (Surface::shaded), the geometric one otherwise.
kernel::Frame frame_at(const Surface& surface, const SurfaceSample& s, double u, double v) {
  using kernel::d3;
  kernel::Frame f = kernel::frame(d3(s.p_u), d3(s.p_v), d3(s.p_uu), d3(s.p_uv), d3(s.p_vv));
  if (surface.shaded()) {
    const ShadingSample h = surface.shading(u, v);
    kernel::shade(f, d3(s.p_u), d3(s.p_v), d3(h.n), d3(h.n_u), d3(h.n_v));
  }
  return f;
}

// Richardson limit 2 g(η) − g(2η) of a quantity at a degenerate point, from the interior.
// `value(u, v)` is evaluated only at non-degenerate points.
template <class T, class Fn>
T limit_inward(const Surface& s, double u, double v, double step, Fn value, T fallback) {
  for (const bool along_u : {false, true}) {
    const Vec2 a = s.nudge_inward(u, v, step, along_u);
    const Vec2 b = s.nudge_inward(u, v, 2 * step, along_u);
    if (compute_frame(s.eval(a.x(), a.y())).degenerate ||
        compute_frame(s.eval(b.x(), b.y())).degenerate)
      continue;
    const T ga = value(a.x(), a.y()), gb = value(b.x(), b.y());
    if constexpr (std::is_same_v<T, double>) {
      return std::max(ga, 2 * ga - gb);  // a bound stays a bound: never extrapolate downward
    } else {
      return (2.0 * ga - gb).normalized();
    }
  }
  return fallback;
}

}  // namespace

// --- per-point formulas ------------------------------------------------------------------
Vec3 exact_normal(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b) {
  return kernel::vec(exact_or_first_order(to_kernel(f), kernel::d3(s.p_u), kernel::d3(s.p_v), b));
}
Vec3 first_order_normal(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b) {
  return kernel::vec(
      kernel::first_order(to_kernel(f), kernel::d3(s.p_u), kernel::d3(s.p_v), b.d_u, b.d_v));
}
Vec3 surface_gradient_normal(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b) {
  return kernel::vec(kernel::surface_gradient_normal(to_kernel(f), kernel::d3(s.p_u),
                                                     kernel::d3(s.p_v), b.d_u, b.d_v));
}
Vec3 course_printed_normal(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b) {
  return kernel::vec(
      kernel::course_printed(to_kernel(f), kernel::d3(s.p_u), kernel::d3(s.p_v), b.d_u, b.d_v));
}
Vec3 surface_gradient(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b) {
  double a, c;
  return kernel::vec(kernel::surface_gradient(to_kernel(f), kernel::d3(s.p_u), kernel::d3(s.p_v),
                                              b.d_u, b.d_v, a, c));
}
double first_order_error_bound(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b) {
  return kernel::first_order_error_bound(to_kernel(f), kernel::d3(s.p_u), kernel::d3(s.p_v), b.d,
                                         b.d_u, b.d_v);
}

// --- whole-surface functions --------------------------------------------------------------
Vec3 displaced_point(const Surface& surface, const Displacement& bump, double u, double v) {
  const SurfaceSample s = surface.eval(u, v);
  const BumpSample b = bump.eval(u, v);
  if (surface.shaded()) return s.p + b.d * surface.shading(u, v).n;
  const SurfaceFrame f = compute_frame(s);
  const Vec3 n = f.degenerate ? surface.frame(u, v).n : f.n;
  return s.p + b.d * n;
}

Vec3 displaced_normal(const Surface& surface, const Displacement& bump, double u, double v,
                      NormalMethod method) {
  if (method == NormalMethod::finite_difference)
    return finite_difference_normal(surface, bump, u, v);
  const SurfaceSample s = surface.eval(u, v);
  const kernel::Frame f = frame_at(surface, s, u, v);
  if (f.degenerate) {
    if (method == NormalMethod::none) return surface.frame(u, v).n;
    return limit_inward<Vec3>(
        surface, u, v, kLimitStep,
        [&](double uu, double vv) { return displaced_normal(surface, bump, uu, vv, method); },
        surface.frame(u, v).n);
  }
  const BumpSample b = bump.eval(u, v);
  return kernel::vec(analytic_normal(method, f, kernel::d3(s.p_u), kernel::d3(s.p_v), b));
}

Vec3 finite_difference_normal(const Surface& surface, const Displacement& bump, double u, double v,
                              double step) {
  const Domain dom = surface.domain();
  if (compute_frame(surface.eval(u, v)).degenerate) {
    // The limit from inside, with the nudges well beyond the stencil's reach.
    return limit_inward<Vec3>(
        surface, u, v, 2 * step,
        [&](double uu, double vv) { return finite_difference_normal(surface, bump, uu, vv, step); },
        surface.frame(u, v).n);
  }
  const auto P = [&](double uu, double vv) { return displaced_point(surface, bump, uu, vv); };
  // Central differences; second-order one-sided ones where the stencil would leave the
  // domain (the continuation past a pole is not the surface's).
  const auto diff = [&](double x, double lo, double hi, double h, auto at) -> Vec3 {
    if (x - h < lo) return (-3.0 * at(x) + 4.0 * at(x + h) - at(x + 2 * h)) / (2 * h);
    if (x + h > hi) return (3.0 * at(x) - 4.0 * at(x - h) + at(x - 2 * h)) / (2 * h);
    return (at(x + h) - at(x - h)) / (2 * h);
  };
  const Vec3 du = diff(u, dom.u0, dom.u1, step * dom.u_extent(), [&](double x) { return P(x, v); });
  const Vec3 dv = diff(v, dom.v0, dom.v1, step * dom.v_extent(), [&](double y) { return P(u, y); });
  return du.cross(dv).normalized();
}

double first_order_error_bound(const Surface& surface, const Displacement& bump, double u,
                               double v) {
  if (surface.shaded()) return kNoBound;
  const SurfaceSample s = surface.eval(u, v);
  const kernel::Frame f = kernel::frame(kernel::d3(s.p_u), kernel::d3(s.p_v), kernel::d3(s.p_uu),
                                        kernel::d3(s.p_uv), kernel::d3(s.p_vv));
  if (f.degenerate)
    return limit_inward<double>(
        surface, u, v, kLimitStep,
        [&](double uu, double vv) { return first_order_error_bound(surface, bump, uu, vv); }, kPi);
  const BumpSample b = bump.eval(u, v);
  return kernel::first_order_error_bound(f, kernel::d3(s.p_u), kernel::d3(s.p_v), b.d, b.d_u,
                                         b.d_v);
}

// --- batch --------------------------------------------------------------------------------
namespace {

using batch::ChunkOut;

inline D3 lane(const double (&x)[3][kChunk], int i) { return {x[0][i], x[1][i], x[2][i]}; }

// Branch-free body shared by the clones: always inlined, so each clone compiles it for
// its own instruction set; __restrict tells the vectorizer the chunks do not overlap.
template <NormalMethod M, bool Shaded = false, bool Points = true>
[[gnu::always_inline]] inline void chunk_body(const SampleChunk& __restrict S,
                                              const BumpChunk& __restrict B, int n,
                                              ChunkOut& __restrict o,
                                              const ShadingChunk* __restrict H = nullptr) {
  for (int i = 0; i < n; ++i) {
    const D3 pu = lane(S.p_u, i), pv = lane(S.p_v, i);
    // A shaded surface replaces the normal and its derivatives: its second derivatives are
    // not read.
    kernel::Frame f;
    if constexpr (Shaded) {
      f = kernel::first_fundamental(pu, pv);
      kernel::shade(f, pu, pv, lane(H->n, i), lane(H->n_u, i), lane(H->n_v, i));
    } else {
      f = kernel::frame(pu, pv, lane(S.p_uu, i), lane(S.p_uv, i), lane(S.p_vv, i));
    }
    const double d = B.d[i], du = B.d_u[i], dv = B.d_v[i];
    D3 m;
    bool ok = true;
    if constexpr (M == NormalMethod::exact) m = kernel::exact(f, pu, pv, d, du, dv, ok);
    if constexpr (M == NormalMethod::first_order) m = kernel::first_order(f, pu, pv, du, dv);
    if constexpr (M == NormalMethod::surface_gradient)
      m = kernel::surface_gradient_normal(f, pu, pv, du, dv);
    if constexpr (M == NormalMethod::course_printed) m = kernel::course_printed(f, pu, pv, du, dv);
    if constexpr (M == NormalMethod::none) m = f.n;
    o.n[0][i] = m.x, o.n[1][i] = m.y, o.n[2][i] = m.z;
    if constexpr (Points) {  // not stored where no displaced point is asked for
      const double dd = M == NormalMethod::none ? 0.0 : d;
      o.p[0][i] = S.p[0][i] + dd * f.n.x;
      o.p[1][i] = S.p[1][i] + dd * f.n.y;
      o.p[2][i] = S.p[2][i] + dd * f.n.z;
    }
    // Singular displaced points (exact: p'_u × p'_v = 0) take the scalar path's fallback.
    o.degenerate[i] = f.degenerate | !ok;
  }
}

WRINKLE_CLONES void chunk_exact(const SampleChunk& __restrict S, const BumpChunk& __restrict B,
                                int n, ChunkOut& __restrict o, bool points) {
  if (points) return chunk_body<NormalMethod::exact, false, true>(S, B, n, o);
  chunk_body<NormalMethod::exact, false, false>(S, B, n, o);
}
WRINKLE_CLONES void chunk_first_order(const SampleChunk& __restrict S,
                                      const BumpChunk& __restrict B, int n, ChunkOut& __restrict o,
                                      bool points) {
  if (points) return chunk_body<NormalMethod::first_order, false, true>(S, B, n, o);
  chunk_body<NormalMethod::first_order, false, false>(S, B, n, o);
}
WRINKLE_CLONES void chunk_surface_gradient(const SampleChunk& __restrict S,
                                           const BumpChunk& __restrict B, int n,
                                           ChunkOut& __restrict o, bool points) {
  if (points) return chunk_body<NormalMethod::surface_gradient, false, true>(S, B, n, o);
  chunk_body<NormalMethod::surface_gradient, false, false>(S, B, n, o);
}
WRINKLE_CLONES void chunk_course(const SampleChunk& __restrict S, const BumpChunk& __restrict B,
                                 int n, ChunkOut& __restrict o, bool points) {
  if (points) return chunk_body<NormalMethod::course_printed, false, true>(S, B, n, o);
  chunk_body<NormalMethod::course_printed, false, false>(S, B, n, o);
}
WRINKLE_CLONES void chunk_none(const SampleChunk& __restrict S, const BumpChunk& __restrict B,
                               int n, ChunkOut& __restrict o, bool points) {
  if (points) return chunk_body<NormalMethod::none, false, true>(S, B, n, o);
  chunk_body<NormalMethod::none, false, false>(S, B, n, o);
}

// A shaded surface (triangle meshes) in one clone set for all methods: the method is a
// run-time switch outside the loop.
WRINKLE_CLONES void chunk_shaded(NormalMethod m, const SampleChunk& __restrict S,
                                 const ShadingChunk& __restrict H, const BumpChunk& __restrict B,
                                 int n, ChunkOut& __restrict o) {
  switch (m) {
    case NormalMethod::exact:
      return chunk_body<NormalMethod::exact, true>(S, B, n, o, &H);
    case NormalMethod::first_order:
    case NormalMethod::finite_difference:
      return chunk_body<NormalMethod::first_order, true>(S, B, n, o, &H);
    case NormalMethod::surface_gradient:
      return chunk_body<NormalMethod::surface_gradient, true>(S, B, n, o, &H);
    case NormalMethod::course_printed:
      return chunk_body<NormalMethod::course_printed, true>(S, B, n, o, &H);
    case NormalMethod::none:
      return chunk_body<NormalMethod::none, true>(S, B, n, o, &H);
  }
}

WRINKLE_CLONES void chunk_bound(const SampleChunk& __restrict S, const BumpChunk& __restrict B,
                                int n, ChunkOut& __restrict o) {
  for (int i = 0; i < n; ++i) {
    const D3 pu = lane(S.p_u, i), pv = lane(S.p_v, i);
    const kernel::Frame f =
        kernel::frame(pu, pv, lane(S.p_uu, i), lane(S.p_uv, i), lane(S.p_vv, i));
    o.bound[i] = kernel::first_order_error_bound(f, pu, pv, B.d[i], B.d_u[i], B.d_v[i]);
    o.degenerate[i] = f.degenerate;
  }
}

// Interleaves the chunk's SoA outputs into Vec3 arrays (either may be null).
WRINKLE_CLONES void interleave_soa(const ChunkOut& __restrict o, int n, double* __restrict normals,
                                   double* __restrict points) {
  if (normals)
    for (int i = 0; i < n; ++i)
      normals[3 * i] = o.n[0][i], normals[3 * i + 1] = o.n[1][i], normals[3 * i + 2] = o.n[2][i];
  if (points)
    for (int i = 0; i < n; ++i)
      points[3 * i] = o.p[0][i], points[3 * i + 1] = o.p[1][i], points[3 * i + 2] = o.p[2][i];
}

// Whether every u[i] and v[i] is finite: x − x is 0 for finite x and NaN otherwise, and a sum
// keeps a NaN. Eight partial sums, so that the loop vectorizes without reassociating (a scalar
// isfinite loop took 0.6 ns a point, 5 % of an exact normal).
WRINKLE_CLONES bool all_finite(const double* __restrict u, const double* __restrict v,
                               std::size_t n) {
  double acc[8] = {};
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (int k = 0; k < 8; ++k) acc[k] += (u[i + k] - u[i + k]) + (v[i + k] - v[i + k]);
  double sum = 0;
  for (; i < n; ++i) sum += (u[i] - u[i]) + (v[i] - v[i]);
  for (const double a : acc) sum += a;
  return sum == 0;
}

void check_sizes(std::size_t n, std::size_t v, std::size_t a, std::size_t b, const char* what) {
  if (v != n || (a != 0 && a != n) || (b != 0 && b != n))
    throw ArgumentError(std::string(what) + ": u, v and outputs must have one size");
}

}  // namespace

namespace batch {

// NaN and infinity are no parameters: refused, naming the first, instead of a silent (0, 0, 1)
// (issue 15.2). One vectorized pass (all_finite), 0.2 ns a point, in pieces on the call's
// threads; the slow scan only names. (On one thread the pass was 4.5 % of a two-thread exact
// batch of 4 M points, while the other thread waited: 1.7 ms of 19.)
void check_finite(std::span<const double> u, std::span<const double> v, const char* what) {
  constexpr std::size_t kCheckPiece = std::size_t{1} << 16;
  std::atomic<bool> finite{true};
  detail::parallel_pieces(u.size(), kCheckPiece, thread_count(),
                          [&](std::size_t first, std::size_t last) {
                            if (!all_finite(u.data() + first, v.data() + first, last - first))
                              finite.store(false, std::memory_order_relaxed);
                          });
  if (finite.load(std::memory_order_relaxed)) return;
  for (std::size_t i = 0; i < u.size(); ++i)
    if (!std::isfinite(u[i]) || !std::isfinite(v[i]))
      throw ArgumentError(std::string(what) + ": (u, v)[" + std::to_string(i) + "] = (" +
                          detail::num(u[i]) + ", " + detail::num(v[i]) + ") is not finite");
}

void chunk_normals(NormalMethod method, const SampleChunk& S, const ShadingChunk* H,
                   const BumpChunk& B, int n, ChunkOut& o, bool points) {
  if (H) return chunk_shaded(method, S, *H, B, n, o);
  switch (method) {
    case NormalMethod::exact:
      return chunk_exact(S, B, n, o, points);
    case NormalMethod::first_order:
      return chunk_first_order(S, B, n, o, points);
    case NormalMethod::surface_gradient:
      return chunk_surface_gradient(S, B, n, o, points);
    case NormalMethod::course_printed:
      return chunk_course(S, B, n, o, points);
    case NormalMethod::none:
      return chunk_none(S, B, n, o, points);
    // Points as for any displaced method; the normals are replaced by the scalar path.
    case NormalMethod::finite_difference:
      return chunk_first_order(S, B, n, o, points);
  }
}

namespace {
// dst[0, m) = src[0, m) by non-temporal stores where the ISA has them (dst 16-byte aligned).
void stream_copy(const double* __restrict src, double* __restrict dst, int m) {
  int i = 0;
#if defined(__SSE2__)
  for (; i + 2 <= m; i += 2) _mm_stream_pd(dst + i, _mm_load_pd(src + i));
#endif
  for (; i < m; ++i) dst[i] = src[i];
}
}  // namespace

void interleave(const ChunkOut& o, int n, double* normals, double* points, bool stream) {
  if (!stream) return interleave_soa(o, n, normals, points);
  alignas(64) double buf[2][3 * kChunk];
  interleave_soa(o, n, normals ? buf[0] : nullptr, points ? buf[1] : nullptr);
  if (normals) stream_copy(buf[0], normals, 3 * n);
  if (points) stream_copy(buf[1], points, 3 * n);
}

bool can_stream(std::span<const Vec3> a) {
  return a.size_bytes() >= kStreamBytes && reinterpret_cast<std::uintptr_t>(a.data()) % 16 == 0;
}

void stream_fence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace batch

void displace_batch(const Surface& surface, const Displacement& bump, std::span<const double> u,
                    std::span<const double> v, NormalMethod method, std::span<Vec3> points,
                    std::span<Vec3> normals, PointMode mode, const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  check_sizes(u.size(), v.size(), points.size(), normals.size(), "displace_batch");
  batch::check_finite(u, v, "displace_batch");
  const bool shaded = surface.shaded();
  batch::displace_chunks(
      u.size(), shaded, method, mode, points, normals,
      [&](std::size_t start, int n, SampleChunk& S, ShadingChunk& H, BumpChunk& B) {
        const double* uc = u.data() + start;
        const double* vc = v.data() + start;
        surface.eval_chunk(uc, vc, n, S);
        if (method != NormalMethod::none) bump.eval_chunk(uc, vc, n, B);
        if (shaded) surface.shading_chunk(uc, vc, n, H);
      },
      [&](std::size_t k) { return displaced_normal(surface, bump, u[k], v[k], method); },
      [&](std::size_t k, bool surface_points) {
        return surface_points ? surface.eval(u[k], v[k]).p
                              : displaced_point(surface, bump, u[k], v[k]);
      });
}

void first_order_error_bound_batch(const Surface& surface, const Displacement& bump,
                                   std::span<const double> u, std::span<const double> v,
                                   std::span<double> out, const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  check_sizes(u.size(), v.size(), out.size(), out.size(), "first_order_error_bound_batch");
  batch::check_finite(u, v, "first_order_error_bound_batch");
  if (surface.shaded()) {
    std::fill(out.begin(), out.end(), kNoBound);
    return;
  }
  detail::parallel_pieces(
      u.size(), batch::kPiece, thread_count(), [&](std::size_t first, std::size_t last) {
        SampleChunk S;
        BumpChunk B;
        ChunkOut o;
        for (std::size_t start = first; start < last; start += kChunk) {
          const int n = static_cast<int>(std::min<std::size_t>(kChunk, last - start));
          surface.eval_chunk(u.data() + start, v.data() + start, n, S);
          bump.eval_chunk(u.data() + start, v.data() + start, n, B);
          chunk_bound(S, B, n, o);
          for (int i = 0; i < n; ++i) {
            const std::size_t k = start + static_cast<std::size_t>(i);
            out[k] =
                o.degenerate[i] ? first_order_error_bound(surface, bump, u[k], v[k]) : o.bound[i];
          }
        }
      });
}

}  // namespace wrinkle::bump
