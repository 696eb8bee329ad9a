// wrinkle/surface/subdivision.hpp — limit surfaces of control meshes (OpenSubdiv Far).
//
// Catmull-Clark (quads and n-gons) and Loop (triangles only) limit surfaces, evaluated with
// exact first and second derivatives in OpenSubdiv's ptex parametrization (docs/MATH.md §1): a
// quad is one face [0,1]², (0,0) at its first vertex, u towards the second, v towards the
// last; an n-gon is n sub-faces, sub-face k with (0,0) at corner k and (1,1) at the center;
// a Loop face is the triangle u, v ≥ 0, u + v ≤ 1.
//
// OpenSubdiv 3.5's quirks, corrected here and each pinned by a test:
//   - n-gon sub-faces: Far returns derivatives 2× (first) and 4× (second) those with respect
//     to the sub-face's (u, v);
//   - Loop: second derivatives come back negated on rotated triangles
//     (PatchParam::IsTriangleRotated);
//   - PatchTable::ComputeLocalPointValues always applies the float stencil table; with
//     double-precision patches the double table is applied directly (else the Gregory
//     end caps' local points are garbage);
//   - the boundary interpolation is set explicitly (the default gives boundary faces of
//     open meshes no patches), smooth corners are not made sharp
//     (generateLegacySharpCornerPatches = false), infinitely sharp creases use exact
//     patches (useInfSharpPatch = true), end caps are Gregory patches.
// Near extraordinary vertices the Gregory end caps' derivatives approximate the limit's
// (Debian's build lacks OPENSUBDIV_GREGORY_EVAL_TRUE_DERIVATIVES); a higher isolation
// `level` shrinks that region. OpenSubdiv stays inside src/.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "wrinkle/core/names.hpp"
#include "wrinkle/surface/mesh_io.hpp"
#include "wrinkle/surface/surface.hpp"

namespace wrinkle {
inline namespace surface {

enum class SubdivisionScheme { catmull_clark, loop };
enum class BoundaryInterpolation {
  edge_only,        ///< boundary edges are B-spline creases, corners smooth (OpenSubdiv EDGE_ONLY)
  edge_and_corner,  ///< boundary edges creased and valence-2 corners sharp
};
inline constexpr NameTable<SubdivisionScheme, 2> kSubdivisionSchemeNames{
    "subdivision scheme",
    {{{SubdivisionScheme::catmull_clark, "catmull-clark"}, {SubdivisionScheme::loop, "loop"}}}};
inline constexpr NameTable<BoundaryInterpolation, 2> kBoundaryInterpolationNames{
    "boundary interpolation",
    {{{BoundaryInterpolation::edge_only, "edge-only"},
      {BoundaryInterpolation::edge_and_corner, "edge-and-corner"}}}};

struct SubdivisionOptions {
  SubdivisionScheme scheme = SubdivisionScheme::catmull_clark;
  /// Adaptive isolation level, 1 … 10. Default 10, by measurement (cube, 160 points 1e-3 to
  /// 0.3 from a corner): mean relative p_u error 3.4e-3 at level 6, 1.8e-3 at 8, 2.2e-5 at 10;
  /// evaluation speed does not depend on the level and building costs 0.26 ms at level 6
  /// against 0.43 ms at 10 (cube; 0.36 against 0.75 ms on the pentagonal prism).
  int level = 10;
  BoundaryInterpolation boundary = BoundaryInterpolation::edge_only;
};

/// A limit surface. Build it directly or with make_subdivision_surface (a shared one); its
/// faces (face()) share its data and stay valid after it is gone.
class SubdivisionSurface {
 public:
  /// Builds the limit surface; throws MeshError (e.g. a non-triangle for Loop) or SpecError
  /// (a level outside 1 … 10).
  SubdivisionSurface(const ControlMesh& mesh, const SubdivisionOptions& options,
                     std::string name = "mesh");
  ~SubdivisionSurface();
  SubdivisionSurface(const SubdivisionSurface&) = delete;
  SubdivisionSurface& operator=(const SubdivisionSurface&) = delete;

  /// Number of ptex faces (quads: one each; n-gons: n each; Loop triangles: one each).
  int face_count() const;
  /// p and its derivatives on ptex face `face` at (u, v). Throws IndexError for a bad face.
  SurfaceSample eval(int face, double u, double v) const;
  /// eval at every (face[i], u[i], v[i]); the spans have one size. On all cores (settings),
  /// the same bits at any thread count; a bad point's error names the first one.
  void eval_batch(std::span<const int> face, std::span<const double> u, std::span<const double> v,
                  std::span<SurfaceSample> out, const BatchSettings& settings = {}) const;
  /// Face-varying texture coordinates and their derivatives (zero if the mesh has none).
  UVSample uv(int face, double u, double v) const;
  bool has_uvs() const;
  const SubdivisionOptions& options() const;

  /// One ptex face as a Surface over [0,1]², for the normal and accuracy machinery.
  SurfacePtr face(int face) const;

 private:
  struct Impl;
  class Face;
  std::shared_ptr<Impl> impl_;
};

using SubdivisionPtr = std::shared_ptr<const SubdivisionSurface>;

/// An upper estimate, in bytes, of what building the limit surface of `mesh` with `options`
/// allocates (OpenSubdiv's refiner, patch table and refined points). Adaptive refinement
/// isolates every irregular feature down to the level, so the cost is, with F faces, I
/// irregular features (corners of non-quad faces under Catmull-Clark, vertices of irregular
/// valence, sharp corners, infinitely sharp crease edges) and semi-sharp creases of sharpness s:
///   4 MB + 1.5 KB · F + 10 KB · I · level + 6 KB · Σ 2^min(level, ⌈s⌉) + 400 B · Σ v²
/// (semi-sharp creases are refined along their whole length, doubling per level; v runs over
/// the sizes of non-quad faces and the valences of irregular vertices, whose patches hold
/// stencils of O(v) points each: a 131 KB PLY of one 65,535-gon grew to 23 GB before this term).
/// Constants set above the peak memory measured for triangle grids, creased quad and triangle
/// grids, regular quad grids (4² … 64² cells, levels 1 … 10), single n-gons and vertices of
/// valence up to 1024; the suite measures estimate / peak RSS
/// at 1.5 … 3.5 (tests/surface/test_subdivision.cpp checks peak ≤ estimate ≤ 12 peak + 12 MB).
/// Building is about 4 s per GB estimated on this project's machine. The constructor refuses meshes whose estimate is over the memory budget
/// (core/limits.hpp) before calling OpenSubdiv, with a MeshError naming the figures.
std::size_t subdivision_memory_estimate(const ControlMesh& mesh, const SubdivisionOptions& options);

/// A shared SubdivisionSurface (what SurfaceSet holds).
SubdivisionPtr make_subdivision_surface(const ControlMesh& mesh, const SubdivisionOptions& options,
                                        std::string name = "mesh");

}  // namespace surface
}  // namespace wrinkle
