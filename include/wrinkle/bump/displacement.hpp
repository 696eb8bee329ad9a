// wrinkle/bump/displacement.hpp — the displacement (bump) interface d(u, v).
//
// A displacement is a scalar field on the surface's parameter domain with exact first
// derivatives; the displaced surface is p'(u,v) = p(u,v) + d(u,v) n(u,v), d in model
// units (docs/MATH.md §2). Batch evaluation works on chunks as Surface does.
#pragma once

#include <memory>
#include <span>
#include <string>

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

  /// Samples at every (u[i], v[i]).
  void eval_batch(std::span<const double> u, std::span<const double> v,
                  std::span<BumpSample> out) const;
};

/// `bump` bound to `surface` (bump itself when it needs no binding).
DisplacementPtr bind(const DisplacementPtr& bump, const SurfacePtr& surface);

}  // namespace bump
}  // namespace wrinkle
