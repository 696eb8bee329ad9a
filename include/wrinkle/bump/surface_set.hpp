// wrinkle/bump/surface_set.hpp — what a surface spec builds: one Surface per face.
//
// An analytic surface is one face over its own domain; a subdivision surface is one face per
// ptex face, each over [0,1]² (triangles u + v ≤ 1 for Loop); a triangle mesh is one face per
// triangle (surface/mesh.hpp). Points are addressed as (face, u, v). The displacement is
// evaluated in each face's (u, v) — or, with "bump_coordinates": "uv" (a mesh's default), in
// texture space (s, t) by the chain rule.
#pragma once

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "wrinkle/bump/accuracy.hpp"
#include "wrinkle/bump/normals.hpp"
#include "wrinkle/core/threads.hpp"
#include "wrinkle/surface/mesh.hpp"
#include "wrinkle/surface/subdivision.hpp"

namespace wrinkle {
inline namespace bump {

/// A face's parameter domain: a rectangle, or for a triangular face the triangle u, v ≥ 0,
/// u + v ≤ 1 inside it.
struct FaceDomain {
  Domain d;
  bool triangular = false;
  /// (u, v) moved onto the domain: clamped to the rectangle, and for a triangular face pulled
  /// back along the ray from the origin onto u + v = 1. Points inside are unchanged. Inline:
  /// out of line, its Vec2 went through memory and stalled on store forwarding (12 % of a 4K
  /// frame, which clamps every fragment's (u, v)).
  Vec2 clamp(Vec2 uv) const {
    double u = std::clamp(uv.x(), d.u0, d.u1), v = std::clamp(uv.y(), d.v0, d.v1);
    if (triangular && u + v > 1) {
      const double s = u + v;
      u = std::min(u / s, 1.0);
      v = std::min(v / s, 1.0 - u);
    }
    return {u, v};
  }
};

struct SurfaceSet {
  std::vector<SurfacePtr> faces;
  SubdivisionPtr subdivision;  ///< set for subdivision specs
  /// Set for triangle meshes (mesh_surface_set): faces[i] is triangle i of this mesh, whose
  /// normals are unit.
  std::shared_ptr<const TriangleMesh> mesh;
  /// The same mesh packed (mesh_surface_set): batches then evaluate it directly, many faces
  /// per chunk, instead of face by face.
  std::shared_ptr<const PackedMesh> packed;
  bool bump_in_uv_space = false;  ///< displacements take (s, t) instead of (u, v)

  int face_count() const { return static_cast<int>(faces.size()); }
  /// Face f; throws IndexError naming it.
  const Surface& face(int f) const;
  /// The displacement as seen by face f (a texture-space wrapper when bump_in_uv_space).
  DisplacementPtr bump_for_face(const DisplacementPtr& bump, int f) const;
  /// True when face f's domain is the triangle u, v ≥ 0, u + v ≤ 1 (Loop faces, mesh
  /// triangles), false for a rectangle (Surface::domain()).
  bool triangular(int f) const;
  /// Face f's domain (two virtual calls: a caller clamping many points keeps it).
  FaceDomain face_domain(int f) const;
  /// face_domain(f).clamp(uv); no virtual call on a mesh's faces.
  Vec2 clamp_to_face(int f, Vec2 uv) const;
};

/// The set of a triangle mesh: its vertex normals made unit, one face per triangle
/// (mesh_faces, which validates it and throws MeshError naming `name`), and `mesh` set, so that
/// batches evaluate chunks of mixed faces in one call. `bump_in_uv_space` as for subdivision.
SurfaceSet mesh_surface_set(TriangleMesh mesh, const std::string& name, bool bump_in_uv_space);

/// A one-face set around an existing surface.
SurfaceSet single_face(SurfacePtr surface);

/// displace_batch over (faces[i], u[i], v[i]); `faces` may be empty for a one-face set.
/// Consecutive points on the same face go through one batch call.
void displace_batch(const SurfaceSet& surface, const DisplacementPtr& bump,
                    std::span<const int> faces, std::span<const double> u,
                    std::span<const double> v, NormalMethod method, std::span<Vec3> points,
                    std::span<Vec3> normals, PointMode mode = PointMode::displaced,
                    const BatchSettings& settings = {});

/// normal_spread_batch over (faces[i], u[i], v[i]), each face's bump as bump_for_face gives it.
void normal_spread_batch(const SurfaceSet& surface, const DisplacementPtr& bump,
                         std::span<const int> faces, std::span<const double> u,
                         std::span<const double> v, std::span<const Footprint> footprints,
                         std::span<const Vec3> normals, bool curvature, std::span<NormalSpread> out,
                         const BatchSettings& settings = {});

/// displace_batch and normal_spread_batch over (faces[i], u[i], v[i]) in one pass where the set
/// allows it (a run of one face); the same results as the two calls, as the Surface form says.
void displace_spread_batch(const SurfaceSet& surface, const DisplacementPtr& bump,
                           std::span<const int> faces, std::span<const double> u,
                           std::span<const double> v, NormalMethod method,
                           std::span<const Footprint> footprints, bool curvature,
                           std::span<Vec3> points, std::span<Vec3> normals,
                           std::span<NormalSpread> spreads, PointMode mode = PointMode::displaced,
                           const BatchSettings& settings = {});

/// The same with the mean normals in `means` and the spreads as arrays (NormalSpreadArrays).
void displace_spread_batch(const SurfaceSet& surface, const DisplacementPtr& bump,
                           std::span<const int> faces, std::span<const double> u,
                           std::span<const double> v, NormalMethod method,
                           std::span<const Footprint> footprints, bool curvature,
                           std::span<Vec3> points, std::span<Vec3> means,
                           const NormalSpreadArrays& spreads, PointMode mode = PointMode::displaced,
                           const BatchSettings& settings = {});

/// first_order_error_bound_batch over (faces[i], u[i], v[i]).
void first_order_error_bound_batch(const SurfaceSet& surface, const DisplacementPtr& bump,
                                   std::span<const int> faces, std::span<const double> u,
                                   std::span<const double> v, std::span<double> out,
                                   const BatchSettings& settings = {});

/// The accuracy study (bump/accuracy.hpp) over a grid × grid of cell centers on every face.
AccuracyReport accuracy_study(const SurfaceSet& surface, const DisplacementPtr& bump, int grid,
                              const BatchSettings& settings = {});

}  // namespace bump
}  // namespace wrinkle
