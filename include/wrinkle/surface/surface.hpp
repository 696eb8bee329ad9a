// wrinkle/surface/surface.hpp — the parametric surface interface p(u, v).
//
// A surface exposes p and its exact first and second partial derivatives at (u, v)
// (docs/MATH.md §1). Everything else — normal, fundamental forms, curvatures,
// displaced normals — is derived from these six vectors, never from finite differences.
//
// Batch evaluation works on chunks of at most kChunk points in structure-of-arrays
// layout, so that one virtual call serves kChunk points and the arithmetic vectorizes.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>

#include "wrinkle/core/threads.hpp"
#include "wrinkle/core/types.hpp"

namespace wrinkle {
inline namespace surface {

/// p(u,v) and its first and second partial derivatives, in model space.
struct SurfaceSample {
  Vec3 p = Vec3::Zero();
  Vec3 p_u = Vec3::Zero(), p_v = Vec3::Zero();
  Vec3 p_uu = Vec3::Zero(), p_uv = Vec3::Zero(), p_vv = Vec3::Zero();
};

/// Points per batch chunk. 64 points × 18 doubles = 9 KiB: the chunk stays in L1.
inline constexpr int kChunk = 64;

/// Structure-of-arrays storage for up to kChunk samples: x[c][i] is component c of point i.
struct SampleChunk {
  alignas(64) double p[3][kChunk];
  alignas(64) double p_u[3][kChunk];
  alignas(64) double p_v[3][kChunk];
  alignas(64) double p_uu[3][kChunk];
  alignas(64) double p_uv[3][kChunk];
  alignas(64) double p_vv[3][kChunk];

  void set(int i, const SurfaceSample& s);
  SurfaceSample get(int i) const;
};

/// Texture coordinates (s, t) at a point and their derivatives along u and v.
struct UVSample {
  Vec2 st = Vec2::Zero(), st_u = Vec2::Zero(), st_v = Vec2::Zero();
};

/// A shading normal field that stands in for p_u × p_v / J (a triangle mesh's interpolated
/// vertex normals): the unit normal n and its exact derivatives.
struct ShadingSample {
  Vec3 n = Vec3::UnitZ(), n_u = Vec3::Zero(), n_v = Vec3::Zero();
};

/// A per-corner tangent frame interpolated as a GL shader interpolates its varyings (a triangle
/// mesh with tangents): the vertex normal N, the tangent T and the bitangent sign w, each linear
/// in (u, v) and none renormalized, so that B = w (N × T) (Mikkelsen's pixel-shader recipe).
struct TangentSpace {
  Vec3 N = Vec3::UnitZ(), T = Vec3::UnitX();
  double w = 1;
};

/// Structure-of-arrays storage for up to kChunk shading samples.
struct ShadingChunk {
  alignas(64) double n[3][kChunk];
  alignas(64) double n_u[3][kChunk];
  alignas(64) double n_v[3][kChunk];
};

struct SurfaceFrame;

/// A parametric surface with exact derivatives. Implementations are immutable after
/// construction and safe to evaluate from several threads at once.
class Surface {
 public:
  virtual ~Surface() = default;

  /// p and its derivatives at (u, v). Defined (finite) for every finite (u, v).
  virtual SurfaceSample eval(double u, double v) const = 0;

  /// Samples at n ≤ kChunk points into `out`. The default calls eval() per point;
  /// built-in surfaces override it with vectorized code (same formulas, SIMD sin/cos,
  /// results within a few ulp of eval()).
  virtual void eval_chunk(const double* u, const double* v, int n, SampleChunk& out) const;

  /// The parameter domain (the textured domain for the plane).
  virtual Domain domain() const { return {}; }

  /// The spec `type` of this surface ("sphere", "torus", ..., "formula").
  virtual std::string type() const = 0;
  /// True when the domain is the triangle u, v ≥ 0, u + v ≤ 1 (Loop faces, mesh triangles)
  /// inside domain()'s rectangle.
  virtual bool triangular() const { return false; }
  /// The face's texture coordinates at (u, v), for surfaces that carry them (subdivision
  /// faces with UVs, triangle meshes with UVs); nullopt for the others.
  virtual std::optional<UVSample> texture_coordinates(double u, double v) const;
  /// True for surfaces whose normal is a shading normal field (shading()) rather than
  /// p_u × p_v / J: a triangle mesh with vertex normals. The displaced surface is then
  /// p + d n with that n, and frame() reports it (see compute_frame's shading overload).
  virtual bool shaded() const { return false; }
  /// The shading normal at (u, v); for surfaces that are not shaded, the frame's normal with
  /// the Weingarten derivatives.
  virtual ShadingSample shading(double u, double v) const;
  /// The interpolated per-corner tangent frame, for surfaces that carry one (triangle meshes
  /// with normals, UVs and tangents); nullopt for the others.
  virtual std::optional<TangentSpace> tangent_space(double u, double v) const;
  /// shading() at n ≤ kChunk points (the default calls it per point).
  virtual void shading_chunk(const double* u, const double* v, int n, ShadingChunk& out) const;

  /// Samples at every (u[i], v[i]); u, v and out have one size. On all cores (settings),
  /// the same bits at any thread count.
  void eval_batch(std::span<const double> u, std::span<const double> v,
                  std::span<SurfaceSample> out, const BatchSettings& settings = {}) const;

  /// The differential-geometric frame at (u, v). At a degenerate point (J = 0: sphere
  /// poles, cone apex, collapsed Bézier edges) every field is the limit taken from the
  /// interior of the domain along v (along u where v gives none), and `degenerate` is set.
  SurfaceFrame frame(double u, double v) const;

  /// Where a point degenerate in v is approached from: (u, v) moved a relative 1e-6 of
  /// the domain towards its interior along v, or along u when `along_u`. Exposed so that
  /// the displaced-normal code takes limits the same way.
  Vec2 nudge_inward(double u, double v, double step, bool along_u) const;
};

using SurfacePtr = std::shared_ptr<const Surface>;

}  // namespace surface
}  // namespace wrinkle
