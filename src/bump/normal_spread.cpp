// The bumped normal's spread over pixel footprints (include/wrinkle/bump/normals.hpp,
// normal_spread_batch; docs/MATH.md §5.2), in chunks: the surface's samples and frames, the
// bump's gradient and its moments over the footprints, then one branch-free kernel per chunk.
#include <algorithm>
#include <cmath>
#include <vector>

#include "../core/detail/parallel.hpp"
#include "../core/detail/simd.hpp"
#include "../surface/detail/frame_kernel.hpp"
#include "detail/batch.hpp"
#include "detail/footprints.hpp"
#include "wrinkle/bump/normals.hpp"
#include "wrinkle/core/error.hpp"

namespace wrinkle::bump {

namespace {

using kernel::D3;

// Per-chunk outputs in structure-of-arrays layout (stored contiguously, so the loop vectorizes).
struct SpreadChunk {
  alignas(64) double mean[3][kChunk];
  alignas(64) double cov[6][kChunk];
  // 1 at a degenerate point, else 0: a double, as every other lane of the loop (one byte would
  // set the vectorization factor to 32 lanes on AVX2, eight registers per double operation, and
  // the kernel spilled more than it computed).
  alignas(64) double degenerate[kChunk];
};

// 1/|x| for the spread's own frames: one division and one square root (the spread is a
// model of the normals' statistics, and needs their unit vectors, not their last bit).
inline double inverse_length(D3 x) { return 1 / std::sqrt(kernel::dot(x, x)); }

// The chunks as __restrict parameters (GCC does not trust restrict-qualified references taken
// from a struct, and would version the loop for aliasing or give up). Four divisions a point:
// the frame's 1/J and three inverse lengths (with `first_order` 1/J and one). On a surface of
// its own (not shaded), n_u, n_v are never formed: [n_u n_v] = [a b] K, K = [[L, M], [M, N]]
// (Weingarten, with the dual basis a = (F p_v − G p_u)/J², b = (F p_u − E p_v)/J²), so both terms
// of the covariance share the projected frame: (I − n̄n̄ᵀ)[a b] (C/|m|² + K Σ K) [a b]ᵀ(I − n̄n̄ᵀ) (docs/MATH.md §5.2).
// `first_order`: the normals are this frame's own m(g), so n̄ = normalize(normals + m(ḡ) − m(g))
// is m(ḡ), without forming m(g) (two divisions fewer; the same to a few ulp).
template <bool curvature, bool shaded, bool first_order = false>
[[gnu::always_inline]] inline void spread_body(
    const SampleChunk& __restrict S, const ShadingChunk& __restrict H,
    const BumpChunk& __restrict B, const MomentsChunk& __restrict M, const double* __restrict sigma,
    const double* __restrict normals, int n, SpreadChunk& __restrict o) {
  for (int i = 0; i < n; ++i) {
    const auto lane = [&](const double(&x)[3][kChunk]) { return D3{x[0][i], x[1][i], x[2][i]}; };
    const D3 pu = lane(S.p_u), pv = lane(S.p_v);
    const double E = kernel::dot(pu, pu), F = kernel::dot(pu, pv), G = kernel::dot(pv, pv);
    const D3 Nc = kernel::cross(pu, pv);
    const double J2 = kernel::dot(Nc, Nc);
    const double J = std::sqrt(J2);  // one square root for the test and 1/J
    const bool degenerate = !(J > kDegenerateJ * (E + G));
    const double iJ = 1 / (degenerate ? 1.0 : J);  // degenerate lanes kept finite
    D3 nn, a, b;
    if constexpr (shaded) {
      nn = lane(H.n), a = iJ * kernel::cross(nn, pv), b = iJ * kernel::cross(pu, nn);
    } else {
      const double idet = iJ * iJ, f = F * idet;
      nn = iJ * Nc, a = f * pv - (G * idet) * pu, b = f * pu - (E * idet) * pv;
    }
    const D3 mm = (nn + M.mean_u[i] * a) + M.mean_v[i] * b;
    const double im = inverse_length(mm);
    D3 nb;  // degenerate lanes are replaced afterwards
    if constexpr (first_order) {
      nb = im * mm;
    } else {
      const D3 nc{normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]};
      const D3 mc = (nn + B.d_u[i] * a) + B.d_v[i] * b;
      const D3 sum = (nc + im * mm) - inverse_length(mc) * mc;
      nb = inverse_length(sum) * sum;
    }
    o.degenerate[i] = degenerate ? 1.0 : 0.0;
    const D3 pa = a - kernel::dot(nb, a) * nb, pb = b - kernel::dot(nb, b) * nb;
    const double im2 = im * im;
    double tuu = im2 * M.c_uu[i], tuv = im2 * M.c_uv[i], tvv = im2 * M.c_vv[i];
    const double suu = sigma[i], suv = sigma[kChunk + i], svv = sigma[2 * kChunk + i];
    if constexpr (curvature && !shaded) {  // + K Σ K
      const double L = kernel::dot(lane(S.p_uu), nn), Mm = kernel::dot(lane(S.p_uv), nn),
                   N = kernel::dot(lane(S.p_vv), nn);
      const double k00 = L * suu + Mm * suv, k01 = L * suv + Mm * svv, k10 = Mm * suu + N * suv,
                   k11 = Mm * suv + N * svv;
      tuu += k00 * L + k01 * Mm, tuv += k00 * Mm + k01 * N, tvv += k10 * Mm + k11 * N;
    }
    // [pa pb] T [pa pb]ᵀ as (pa tuu + pb tuv) paᵀ + (pa tuv + pb tvv) pbᵀ.
    D3 r0 = tuu * pa + tuv * pb, r1 = tuv * pa + tvv * pb;
    double c[6] = {r0.x * pa.x + r1.x * pb.x, r0.x * pa.y + r1.x * pb.y, r0.x * pa.z + r1.x * pb.z,
                   r0.y * pa.y + r1.y * pb.y, r0.y * pa.z + r1.y * pb.z, r0.z * pa.z + r1.z * pb.z};
    if constexpr (curvature && shaded) {  // a shading normal field's own n_u, n_v: + G Σ Gᵀ
      const D3 hu = lane(H.n_u), hv = lane(H.n_v);
      const D3 gu = hu - kernel::dot(nb, hu) * nb, gv = hv - kernel::dot(nb, hv) * nb;
      r0 = suu * gu + suv * gv, r1 = suv * gu + svv * gv;
      c[0] += r0.x * gu.x + r1.x * gv.x, c[1] += r0.x * gu.y + r1.x * gv.y;
      c[2] += r0.x * gu.z + r1.x * gv.z, c[3] += r0.y * gu.y + r1.y * gv.y;
      c[4] += r0.y * gu.z + r1.y * gv.z, c[5] += r0.z * gu.z + r1.z * gv.z;
    }
    o.mean[0][i] = nb.x, o.mean[1][i] = nb.y, o.mean[2][i] = nb.z;
    for (int k = 0; k < 6; ++k) o.cov[k][i] = c[k];
  }
}

WRINKLE_CLONES void spread_kernel(const SampleChunk& __restrict S, const ShadingChunk& __restrict H,
                                  const BumpChunk& __restrict B, const MomentsChunk& __restrict M,
                                  const double* __restrict sigma, const double* __restrict normals,
                                  int n, bool curvature, bool shaded, bool first_order,
                                  SpreadChunk& __restrict o) {
  if (first_order && !shaded)
    return curvature ? spread_body<true, false, true>(S, H, B, M, sigma, normals, n, o)
                     : spread_body<false, false, true>(S, H, B, M, sigma, normals, n, o);
  if (curvature)
    shaded ? spread_body<true, true>(S, H, B, M, sigma, normals, n, o)
           : spread_body<true, false>(S, H, B, M, sigma, normals, n, o);
  else
    shaded ? spread_body<false, true>(S, H, B, M, sigma, normals, n, o)
           : spread_body<false, false>(S, H, B, M, sigma, normals, n, o);
}

// Where spread_chunk writes: NormalSpread records, or the mean normals and the arrays.
struct SpreadSink {
  NormalSpread* records = nullptr;
  Vec3* means = nullptr;
  NormalSpreadArrays arrays;
};

// One chunk's spreads from its samples, gradients and moments into out at [start, start + n),
// normals the chunk's bumped normals (by any method; `first_order`: by
// NormalMethod::first_order, and then they may be null). At a degenerate point (a pole) the
// mean is pole(i): normals[i], or its scalar path when there are none; no spread. The means
// may overwrite the normals (the same index).
template <class Pole>
void spread_chunk(const SampleChunk& S, const ShadingChunk& H, const BumpChunk& B,
                  const MomentsChunk& M, const Footprint* footprints, const Vec3* normals, int n,
                  bool curvature, bool shaded, bool first_order, const SpreadSink& out,
                  std::size_t start, Pole&& pole) {
  SpreadChunk O;
  alignas(64) double sigma[3 * kChunk] = {};  // = {}: GCC 12 -Wmaybe-uninitialized
  footprint_covariances(footprints, n, sigma, sigma + kChunk, sigma + 2 * kChunk);
  spread_kernel(S, H, B, M, sigma, normals ? normals[0].data() : nullptr, n, curvature, shaded,
                first_order, O);
  for (int i = 0; i < n; ++i)
    if (O.degenerate[i] != 0) {
      const Vec3 m = pole(i);
      for (int j = 0; j < 3; ++j) O.mean[j][i] = m[j];
      for (int k = 0; k < 6; ++k) O.cov[k][i] = 0;
    }
  if (out.records) {
    for (int i = 0; i < n; ++i) {
      NormalSpread& r = out.records[start + static_cast<std::size_t>(i)];
      r.length = M.length[i];
      r.mean = Vec3(O.mean[0][i], O.mean[1][i], O.mean[2][i]);
      for (int k = 0; k < 6; ++k) r.cov[static_cast<std::size_t>(k)] = O.cov[k][i];
    }
    return;
  }
  Vec3* means = out.means + start;
  for (int i = 0; i < n; ++i) means[i] = Vec3(O.mean[0][i], O.mean[1][i], O.mean[2][i]);
  for (int k = 0; k < 6; ++k)
    std::copy_n(O.cov[k], n, out.arrays.cov[static_cast<std::size_t>(k)] + start);
  std::copy_n(M.length, n, out.arrays.length + start);
}

void check_spread_sizes(std::size_t n, std::size_t v, std::size_t footprints, std::size_t normals,
                        std::size_t out) {
  if (v != n || footprints != n || normals != n || out != n)
    throw ArgumentError("u, v, footprints, normals and out must have one size");
}

}  // namespace

void normal_spread_batch(const Surface& surface, const Displacement& bump,
                         std::span<const double> u, std::span<const double> v,
                         std::span<const Footprint> footprints, std::span<const Vec3> normals,
                         bool curvature, std::span<NormalSpread> out,
                         const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  check_spread_sizes(u.size(), v.size(), footprints.size(), normals.size(), out.size());
  batch::check_finite(u, v, "normal_spread_batch");
  const bool shaded = surface.shaded();
  SampleChunk S;
  ShadingChunk H;
  BumpChunk B;
  MomentsChunk M;
  for (std::size_t start = 0; start < u.size(); start += kChunk) {
    const int n = static_cast<int>(std::min<std::size_t>(kChunk, u.size() - start));
    const double *uc = u.data() + start, *vc = v.data() + start;
    surface.eval_chunk(uc, vc, n, S);
    if (shaded) surface.shading_chunk(uc, vc, n, H);
    bump.eval_moments_chunk(uc, vc, footprints.data() + start, n, B, M);
    const Vec3* nc = normals.data() + start;
    spread_chunk(S, H, B, M, footprints.data() + start, nc, n, curvature, shaded, false,
                 SpreadSink{out.data(), nullptr, {}}, start, [&](int i) { return nc[i]; });
  }
}

namespace {

// Both forms of displace_spread_batch: the checks, then one pass (or the two calls).
void displace_spread(const Surface& surface, const Displacement& bump, std::span<const double> u,
                     std::span<const double> v, NormalMethod method,
                     std::span<const Footprint> footprints, bool curvature, std::span<Vec3> points,
                     std::span<Vec3> normals, const SpreadSink& sink, PointMode mode) {
  if (!points.empty() && points.size() != u.size())
    throw ArgumentError("displace_spread_batch: u, v and points must have one size");
  if (method == NormalMethod::none) {  // the spread still sees the bump's own gradient
    displace_batch(surface, bump, u, v, method, points, normals, mode);
    if (sink.records)
      return normal_spread_batch(surface, bump, u, v, footprints, normals, curvature,
                                 std::span<NormalSpread>(sink.records, u.size()));
    std::vector<NormalSpread> r(u.size());
    normal_spread_batch(surface, bump, u, v, footprints, normals, curvature, r);
    for (std::size_t k = 0; k < r.size(); ++k) {
      sink.means[k] = r[k].mean;
      for (std::size_t j = 0; j < 6; ++j) sink.arrays.cov[j][k] = r[k].cov[j];
      sink.arrays.length[k] = r[k].length;
    }
    return;
  }
  batch::check_finite(u, v, "displace_spread_batch");
  const bool shaded = surface.shaded();
  const bool first_order = method == NormalMethod::first_order;
  // Means in place of first-order normals at the surface's points (a renderer's bump): the
  // normals are never formed, as n̄ = m(ḡ) does not read them (the poles take the scalar path).
  const bool samples_only = sink.means && first_order && !shaded && mode == PointMode::surface;
  struct Scratch {
    MomentsChunk M;
  };
  batch::displace_chunks<Scratch>(
      u.size(), shaded, method, mode, points, samples_only ? std::span<Vec3>() : normals,
      [&](std::size_t start, int n, SampleChunk& S, ShadingChunk& H, BumpChunk& B, Scratch& X) {
        const double *uc = u.data() + start, *vc = v.data() + start;
        surface.eval_chunk(uc, vc, n, S);
        bump.eval_moments_chunk(uc, vc, footprints.data() + start, n, B, X.M);
        if (shaded) surface.shading_chunk(uc, vc, n, H);
      },
      [&](std::size_t k) { return displaced_normal(surface, bump, u[k], v[k], method); },
      [&](std::size_t k, bool surface_points) {
        return surface_points ? surface.eval(u[k], v[k]).p
                              : displaced_point(surface, bump, u[k], v[k]);
      },
      [&](std::size_t start, int n, const SampleChunk& S, const ShadingChunk& H, const BumpChunk& B,
          Scratch& X) {
        const Vec3* nc = samples_only ? nullptr : normals.data() + start;
        spread_chunk(S, H, B, X.M, footprints.data() + start, nc, n, curvature, shaded, first_order,
                     sink, start, [&](int i) {
                       const std::size_t k = start + static_cast<std::size_t>(i);
                       if (!samples_only) return nc[i];
                       if (!points.empty()) points[k] = surface.eval(u[k], v[k]).p;
                       return displaced_normal(surface, bump, u[k], v[k], method);
                     });
      },
      samples_only);
}

}  // namespace

void displace_spread_batch(const Surface& surface, const Displacement& bump,
                           std::span<const double> u, std::span<const double> v,
                           NormalMethod method, std::span<const Footprint> footprints,
                           bool curvature, std::span<Vec3> points, std::span<Vec3> normals,
                           std::span<NormalSpread> spreads, PointMode mode,
                           const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  check_spread_sizes(u.size(), v.size(), footprints.size(), normals.size(), spreads.size());
  displace_spread(surface, bump, u, v, method, footprints, curvature, points, normals,
                  SpreadSink{spreads.data(), nullptr, {}}, mode);
}

void displace_spread_batch(const Surface& surface, const Displacement& bump,
                           std::span<const double> u, std::span<const double> v,
                           NormalMethod method, std::span<const Footprint> footprints,
                           bool curvature, std::span<Vec3> points, std::span<Vec3> means,
                           const NormalSpreadArrays& spreads, PointMode mode,
                           const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  if (v.size() != u.size() || footprints.size() != u.size() || means.size() != u.size())
    throw ArgumentError("displace_spread_batch: u, v, footprints and means must have one size");
  for (double* p : spreads.cov)
    if (!p && !u.empty()) throw ArgumentError("displace_spread_batch: a covariance array is null");
  if (!spreads.length && !u.empty())
    throw ArgumentError("displace_spread_batch: the length array is null");
  displace_spread(surface, bump, u, v, method, footprints, curvature, points, means,
                  SpreadSink{nullptr, means.data(), spreads}, mode);
}

}  // namespace wrinkle::bump
