// bump/detail: the chunk loop of displace_batch, shared by one surface (bump/normals.cpp) and a
// triangle mesh's mixed faces (bump/surface_set.cpp). The callers differ only in how a chunk's
// samples are evaluated and in the scalar fallback of its degenerate points.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

#include "../../core/detail/parallel.hpp"
#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/bump/normals.hpp"
#include "wrinkle/core/threads.hpp"

namespace wrinkle::bump::batch {

/// Per-chunk outputs in structure-of-arrays layout, so that the kernels store contiguously and
/// vectorize; store_chunk interleaves them into Vec3 afterwards.
struct ChunkOut {
  alignas(64) double n[3][kChunk];
  alignas(64) double p[3][kChunk];
  alignas(64) double bound[kChunk];
  unsigned char degenerate[kChunk];
};

/// The normals by `method` (finite_difference: first-order, replaced by the scalar path) and,
/// with `points`, the displaced points of one chunk (o.p is left unset without); H is non-null
/// for a shaded surface (a mesh's vertex normals), whose points are always set.
void chunk_normals(NormalMethod method, const SampleChunk& S, const ShadingChunk* H,
                   const BumpChunk& B, int n, ChunkOut& o, bool points = true);

/// ArgumentError naming the first (u[i], v[i]) that is not finite, prefixed by `what`.
void check_finite(std::span<const double> u, std::span<const double> v, const char* what);

/// Interleaves a chunk's SoA outputs into Vec3 arrays (either may be null); with `stream`, by
/// non-temporal stores (the arrays 16-byte aligned; stream_fence() before another thread reads).
void interleave(const ChunkOut& o, int n, double* normals, double* points, bool stream = false);

/// Outputs from this size on are written around the caches: a batch this large does not stay
/// in them, and writing its lines without first reading them saves a third of the traffic of
/// displace_batch's normals (issue 20: 4 M points scaled 1.69× from one thread to two, bound by
/// memory, with ordinary stores).
inline constexpr std::size_t kStreamBytes = std::size_t{32} << 20;

/// Whether an output array is large enough and aligned for streaming stores.
bool can_stream(std::span<const Vec3> a);

/// Orders this thread's streaming stores before its later stores (the end of a piece).
void stream_fence();

/// Whether any of a chunk's first n points is degenerate: eight flags a word (almost never).
inline bool any_degenerate(const ChunkOut& o, int n) {
  std::uint64_t any = 0;
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, o.degenerate + i, 8);
    any |= w;
  }
  for (; i < n; ++i) any |= o.degenerate[i];
  return any != 0;
}

/// Points per piece of a parallel batch: 64 chunks, small enough to balance two threads on
/// a few thousand points, large enough that a piece costs far more than its scheduling.
inline constexpr std::size_t kPiece = 64 * kChunk;

/// The pieces of a batch of `count` points: kPiece, grown up to 16-fold on large batches so that
/// there are still 64 pieces or more. Each thread's next piece starts a new stream of loads and
/// streaming stores, which the prefetchers take a while to follow: on 4 M points, pieces 16
/// times larger made two threads 1.6 % (exact) and 3.6 % (first-order) faster over four
/// alternate runs (one thread runs a batch as one piece).
inline std::size_t piece_of(std::size_t count) {
  const std::size_t grown = count / 64 / kChunk * kChunk;
  return std::clamp(grown, kPiece, 16 * kPiece);
}

/// No per-piece scratch and nothing after a chunk: displace_batch itself.
struct NoScratch {};
struct NoAfter {
  void operator()(std::size_t, int, const SampleChunk&, const ShadingChunk&, const BumpChunk&,
                  NoScratch&) const {}
};

/// displace_batch's loop over `count` points, in pieces of kPiece on thread_count() threads
/// (a point's result depends on nothing but the point, so it is the same at any count).
/// fill(start, n, S, H, B, X) evaluates the samples of points [start, start + n) (H only when
/// `shaded`; B only for a method other than none) and anything else the chunk's `after` needs
/// into X, a Scratch of the piece's own; scalar_normal(k) and scalar_point(k, surface_points)
/// are the scalar path of point k, taken where the chunk found a degenerate point (and for every
/// normal of the finite-difference oracle); after(start, n, S, H, B, X) runs once the chunk's
/// points and normals are stored. All are called from several threads at once.
/// With `samples_only` (no normals asked for, and surface points: PointMode::surface), no
/// normal kernel runs: the points are the surface's samples, and `after` must replace the
/// degenerate ones itself.
template <class Scratch = NoScratch, class Fill, class ScalarNormal, class ScalarPoint,
          class After = NoAfter>
void displace_chunks(std::size_t count, bool shaded, NormalMethod method, PointMode mode,
                     std::span<Vec3> points, std::span<Vec3> normals, Fill fill,
                     ScalarNormal scalar_normal, ScalarPoint scalar_point, After after = {},
                     bool samples_only = false) {
  const bool surface_points = mode == PointMode::surface || method == NormalMethod::none;
  const bool want_points = !points.empty(), want_normals = !normals.empty();
  if (!want_points && !want_normals && !samples_only) return;
  const bool fd = method == NormalMethod::finite_difference;
  const bool stream = (!want_normals || can_stream(normals)) &&
                      (!want_points || surface_points || can_stream(points)) &&
                      (want_normals || (want_points && !surface_points));
  const std::size_t piece = piece_of(count);
  detail::parallel_pieces(count, piece, thread_count(), [&](std::size_t first, std::size_t last) {
    SampleChunk S;
    BumpChunk B;
    ChunkOut o;
    ShadingChunk H;
    Scratch X;
    for (std::size_t start = first; start < last; start += kChunk) {
      const int n = static_cast<int>(std::min<std::size_t>(kChunk, last - start));
      if constexpr (std::is_same_v<Scratch, NoScratch>)
        fill(start, n, S, H, B);
      else
        fill(start, n, S, H, B, X);
      if (method == NormalMethod::none)
        std::fill_n(B.d, n, 0.0), std::fill_n(B.d_u, n, 0.0), std::fill_n(B.d_v, n, 0.0);
      if (want_points && surface_points)
        for (int i = 0; i < n; ++i)
          points[start + static_cast<std::size_t>(i)] = Vec3(S.p[0][i], S.p[1][i], S.p[2][i]);
      if (samples_only && !want_normals && surface_points) {  // the points are the samples
        after(start, n, S, H, B, X);
        continue;
      }
      chunk_normals(method, S, shaded ? &H : nullptr, B, n, o, want_points && !surface_points);
      interleave(o, n, want_normals ? normals[start].data() : nullptr,
                 want_points && !surface_points ? points[start].data() : nullptr, stream);
      if (!fd && !any_degenerate(o, n)) {
        after(start, n, S, H, B, X);
        continue;
      }
      for (int i = 0; i < n; ++i) {
        const std::size_t k = start + static_cast<std::size_t>(i);
        if (!o.degenerate[i] && !fd) continue;
        if (want_normals) normals[k] = scalar_normal(k);
        if (want_points && o.degenerate[i]) points[k] = scalar_point(k, surface_points);
      }
      after(start, n, S, H, B, X);
    }
    if (stream) stream_fence();
  });
}
}  // namespace wrinkle::bump::batch
