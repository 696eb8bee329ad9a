// wrinkle/bump/displacement.hpp — the displacement (bump) interface d(u, v).
//
// A displacement is a scalar field on the surface's parameter domain with exact first
// derivatives; the displaced surface is p'(u,v) = p(u,v) + d(u,v) n(u,v), d in model
// units (docs/MATH.md §2). Batch evaluation works on chunks as Surface does.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>

#include "wrinkle/core/threads.hpp"
#include "wrinkle/surface/mesh.hpp"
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

/// n ≤ kChunk points (face[i], u[i], v[i]) of a triangle mesh's faces, any faces in one chunk,
/// with the samples PackedMesh::eval_chunk made for them (H: null without vertex normals; T:
/// null without texture coordinates).
struct MeshChunk {
  const PackedMesh& mesh;
  const int* face;
  const double *u, *v;
  int n;
  const SampleChunk& S;
  const ShadingChunk* H;
  const TextureChunk* T;
};

/// A pixel's footprint in (u, v): the parameter steps of one pixel along the screen's x and y.
/// The pixel is a box, so (u, v) spreads around the point with covariance
/// Σ = (ax axᵀ + ay ayᵀ) / 12 (docs/MATH.md §5.2).
struct Footprint {
  Vec2 ax = Vec2::Zero(), ay = Vec2::Zero();
  Eigen::Matrix2d covariance() const {
    return (ax * ax.transpose() + ay * ay.transpose()) * (1.0 / 12);
  }
  /// The unscented transform's half steps √(2λ) e for the eigenpairs (λ, e) of Σ (zero for a
  /// point footprint): the four points (u, v) ± step[k] have Σ's mean and covariance.
  void unscented_steps(Vec2 (&step)[2]) const;
};

/// The gradient (d_u, d_v) over a footprint: its mean and covariance.
struct GradientMoments {
  Vec2 mean = Vec2::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  /// |E[n']| of the unit tangent-space normals over the footprint, where the bump holds them
  /// (a normal map's mip levels: Toksvig's input); NaN where it does not.
  double normal_length = std::numeric_limits<double>::quiet_NaN();
};

/// Structure-of-arrays gradient moments of up to kChunk points.
struct MomentsChunk {
  alignas(64) double mean_u[kChunk];
  alignas(64) double mean_v[kChunk];
  alignas(64) double c_uu[kChunk];
  alignas(64) double c_uv[kChunk];
  alignas(64) double c_vv[kChunk];
  alignas(64) double length[kChunk];
  void set(int i, const GradientMoments& m) {
    mean_u[i] = m.mean.x(), mean_v[i] = m.mean.y(), c_uu[i] = m.cov(0, 0), c_uv[i] = m.cov(0, 1),
    c_vv[i] = m.cov(1, 1), length[i] = m.normal_length;
  }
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

  /// Whether eval_mesh_chunk serves this mesh: bumps that depend on the surface (bound_to ≠
  /// nullptr) but can evaluate a chunk of any faces of a mesh without being bound face by face
  /// (a normal map decoding in the mesh's tangent frames). False by default.
  virtual bool evaluates_on(const PackedMesh& mesh) const;
  /// Samples at a mesh chunk's points, as the versions bound to each face would give them
  /// (only called where evaluates_on is true; the default throws).
  virtual void eval_mesh_chunk(const MeshChunk& chunk, BumpChunk& out) const;

  /// The gradient's mean and covariance over the footprint `fp` at (u, v), for filtering the
  /// specular lobe (RenderSettings, Material::specular_aa; docs/MATH.md §5.2). Waves, noise,
  /// sums, scales and normal maps give theirs in closed form or from mip levels; the default
  /// is the unscented transform of the footprint: the exact gradient at the four points
  /// (u, v) ± √(2λ) e of Σ's eigenpairs (λ, e), exact for a gradient linear over the footprint.
  virtual GradientMoments gradient_moments(double u, double v, const Footprint& fp) const;
  /// The moments at n ≤ kChunk points; the default calls gradient_moments() per point.
  virtual void gradient_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                                      MomentsChunk& out) const;
  /// eval_chunk and gradient_moments_chunk at once, with the same results: a bump whose
  /// moments reuse its own evaluation (the waves' sines) overrides it. The default calls both.
  virtual void eval_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                                  BumpChunk& out, MomentsChunk& moments) const;

  /// Samples at every (u[i], v[i]). On all cores (settings), the same bits at any thread count.
  void eval_batch(std::span<const double> u, std::span<const double> v, std::span<BumpSample> out,
                  const BatchSettings& settings = {}) const;
};

/// `bump` bound to `surface` (bump itself when it needs no binding).
DisplacementPtr bind(const DisplacementPtr& bump, const SurfacePtr& surface);

}  // namespace bump
}  // namespace wrinkle
