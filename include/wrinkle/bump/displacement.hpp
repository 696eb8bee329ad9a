// wrinkle/bump/displacement.hpp — the displacement (bump) interface d(u, v).
//
// A displacement is a scalar field on the surface's parameter domain with exact first
// derivatives; the displaced surface is p'(u,v) = p(u,v) + d(u,v) n(u,v), d in model
// units (docs/MATH.md §2). Batch evaluation works on chunks as Surface does.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "wrinkle/surface/surface.hpp"

namespace wrinkle {
inline namespace bump {

/// d(u,v) and its first partial derivatives.
struct BumpSample {
  double d = 0, d_u = 0, d_v = 0;
};

/// Structure-of-arrays storage for up to kChunk bump samples.
struct BumpChunk {
  alignas(64) double d[kChunk];
  alignas(64) double d_u[kChunk];
  alignas(64) double d_v[kChunk];
  void set(int i, const BumpSample& b) { d[i] = b.d, d_u[i] = b.d_u, d_v[i] = b.d_v; }
  BumpSample get(int i) const { return {d[i], d_u[i], d_v[i]}; }
};

class Displacement;
using DisplacementPtr = std::shared_ptr<const Displacement>;

/// A displacement with exact derivatives; immutable and thread-safe once built.
class Displacement {
 public:
  virtual ~Displacement() = default;

  /// d, d_u, d_v at (u, v). Finite for every finite (u, v).
  virtual BumpSample eval(double u, double v) const = 0;

  /// Samples at n ≤ kChunk points; the default calls eval() per point.
  virtual void eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const;

  /// The spec `type` ("waves", "gaussian", "noise", "sum", ...).
  virtual std::string type() const = 0;

  /// A displacement that depends on the surface it bumps (a solid texture T(p(u, v))) returns
  /// its version bound to `surface`; the others return nullptr: "use me as I am". Sums and
  /// scales pass the binding on to their terms. SurfaceSet::bump_for_face binds per face.
  virtual DisplacementPtr bound_to(const SurfacePtr& surface) const;

  /// Samples at every (u[i], v[i]).
  void eval_batch(std::span<const double> u, std::span<const double> v,
                  std::span<BumpSample> out) const;
};

/// `bump` bound to `surface` (bump itself when it needs no binding).
DisplacementPtr bind(const DisplacementPtr& bump, const SurfacePtr& surface);

}  // namespace bump
}  // namespace wrinkle
