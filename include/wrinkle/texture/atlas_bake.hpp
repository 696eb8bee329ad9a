// wrinkle/texture/atlas_bake.hpp — normal maps baked into a tessellation's atlas against the
// frame an engine will decode them in, and what that engine loses.
//
// The mesh is the one exported (bump/tessellate.hpp: welded, with its atlas; corner tangents
// from MikkTSpace). Per texel whose center lies in a triangle (in texture space; the first
// triangle wins a shared edge), with barycentric weights b:
//   (face, u, v) = that triangle's face at Σ b_k (u_k, v_k), its own corner parameters;
//   n = the exact displaced normal of the surface there (or the method asked for);
//   N = Σ b_k N_k, T = Σ b_k T_k, w = Σ b_k w_k, B = w (N × T), none renormalized — the vertex
//       values as the file stores them (floats; N and T unit, w ±1): Mikkelsen's pixel shader;
//   m = normalize([T B N]⁻¹ n), stored as ½ m + ½ (green negated for DirectX).
// A renderer that decodes m and forms normalize(m.x T + m.y B + m.z N) with the same
// interpolated frame gets n back, up to the map's quantization: the bake needs no assumption
// that the frame is orthonormal or that the mesh is fine.
// Texels no triangle covers are filled from their covered neighbors, ring by ring, `dilate`
// rings deep (at least 4, so that bilinear lookups and mips do not reach across a chart's
// border into unrelated texels); the rest stay flat (0.5, 0.5, 1).
#pragma once

#include <cstddef>
#include <vector>

#include "wrinkle/bump/tessellate.hpp"
#include "wrinkle/texture/image.hpp"
#include "wrinkle/texture/normal_map.hpp"

namespace wrinkle {
inline namespace texture {

struct AtlasBakeOptions {
  int size = 1024;  ///< the map is size × size texels, 16 … 16384
  NormalMapConvention convention = NormalMapConvention::opengl;
  NormalMethod method = NormalMethod::exact;  ///< the normal baked
  int dilate = 8;                             ///< rings of gutter filled, ≥ 4
  /// Keep every covered texel's sample (AtlasBake below; about 140 bytes a texel), for
  /// engine_loss. Without them a bake holds the map and blocks of 65,536 texels.
  bool keep_samples = false;
  int threads = 0;  ///< 0: thread_count() (set_default_threads, WRINKLE_THREADS, all cores)
};

inline constexpr double kSingularFrame = 0.01;

struct AtlasBake {
  Image map;                ///< 3 channels in [0, 1], not yet quantized
  std::size_t covered = 0;  ///< texels whose center lies in a triangle
  /// With keep_samples, per covered texel (index j · size + i): the normal baked, and the
  /// interpolated frame it was expressed in.
  std::vector<std::size_t> texel;
  std::vector<int> face;  ///< the surface point of each: (face, u, v)
  std::vector<double> u, v;
  std::vector<Vec3> normal, N, T;
  std::vector<double> w;
  std::size_t dilated = 0;  ///< gutter texels filled
  /// Covered texels whose interpolated frame is nearly singular, |det [T B N]| < kSingularFrame
  /// (a degenerate mesh: a torus of 2 cells a side, whose normals cancel): an engine cannot
  /// decode the map there.
  std::size_t singular = 0;
  NormalMapConvention convention = NormalMapConvention::opengl;  ///< the map's, as baked
};

/// Bakes as described above. `t` must come from tessellate() with corner tangents (3 per
/// triangle: mikktspace_tangents(t.mesh)); throws ArgumentError otherwise, for a bad size or
/// dilation, and Error when the map would exceed the memory budget.
AtlasBake bake_atlas(const SurfaceSet& surface, const DisplacementPtr& bump, const Tessellation& t,
                     const AtlasBakeOptions& options);

/// The normal a renderer decodes from texel value `rgb` (in [0, 1]) in the frame (N, T, w):
/// normalize(m.x T + m.y B + m.z N), B = w (N × T), m = 2 rgb − 1 (green negated for DirectX).
Vec3 engine_normal(const Vec3& rgb, const Vec3& N, const Vec3& T, double w,
                   NormalMapConvention convention);

/// Angles (degrees) over a bake's covered texel centers.
struct AngleSummary {
  double max = 0, median = 0, p99 = 0;
  std::size_t count = 0;
};
AngleSummary angle_summary(std::vector<double> degrees);

/// What a renderer loses at the covered texel centers of `bake` (baked with keep_samples) when
/// it decodes the map quantized to `bits` (8 or 16): the angle between the baked normal and engine_normal of the
/// stored texel, and the quantization bound, the largest angle a rounding of each component by
/// half a step can make through the texel's frame (asin(σ_max([T B N]) √3 / (2^bits − 1) /
/// |[T B N] m|), about 0.39° at 8 bits for an orthonormal frame).
struct EngineLoss {
  int bits = 8;
  AngleSummary angle;
  double bound = 0;  ///< degrees, the largest over the texels
};
EngineLoss engine_loss(const AtlasBake& bake, int bits);

/// The normal an asset carries for `surface`: the exact one, except on a shaded surface (a
/// triangle mesh with vertex normals), where the exact normal of p + d n is the facet's and a
/// smooth frame cannot carry it: there the first-order normal of the shading normal
/// (Mikkelsen's recipe; what wrinkle's renderer and engines draw on meshes).
NormalMethod reference_method(const SurfaceSet& surface);

/// The mesh and map an engine gets, as `wrinkle export` makes them: tessellate() at
/// `resolution` (welded, in the surface's atlas laid out for a map of `map.size`), MikkTSpace
/// corner tangents, and, if map.size > 0, the map baked against them. `bump` may be null: the
/// map then carries the surface's own normal in the mesh's frame. With `displace` the bump is
/// in the geometry too (its vertex normals by map.method), and the map carries what the mesh
/// does not resolve. map.method is the normal baked: reference_method(surface) for an export.
struct EngineAssetOptions {
  int resolution = 16;
  bool displace = false;
  AtlasBakeOptions map;  ///< size 0: no map
  int threads = 0;  ///< 0: thread_count(); else the threads of the whole asset (map.threads too)
};
struct EngineAsset {
  Tessellation tessellation;  ///< its mesh has corner tangents
  AtlasBake bake;             ///< an empty map without one
};
EngineAsset make_engine_asset(const SurfaceSet& surface, const DisplacementPtr& bump,
                              const EngineAssetOptions& options);

/// How far an engine's normal is from the reference one (reference_method: the exact normal,
/// or the first-order one on a shaded mesh) on `asset` (baked with keep_samples and that
/// method), and where the loss comes from:
/// - quantization: engine_loss at 8 and 16 bits, at the covered texel centers;
/// - texel interpolation: at `points` random points between the centers (uniform over the
///   atlas, seeded; only where all four bilinear taps are covered texels, away from gutters),
///   the float map filtered bilinearly and decoded in the mesh's interpolated frame;
/// - tangent frame: at the centers, the float map decoded in an orthonormalized frame
///   (N unit, T made ⟂ N and unit), as a renderer that re-orthogonalizes per pixel does;
/// - and, for comparison, the first-order (Blinn) normal at the centers (count 0 without a
///   bump, or when it is the reference).
struct EngineLossReport {
  std::size_t texels = 0;
  EngineLoss bits8, bits16;
  AngleSummary interpolation, frame, first_order;
};
EngineLossReport engine_loss_report(const SurfaceSet& surface, const DisplacementPtr& bump,
                                    const EngineAsset& asset, std::size_t points = 65536,
                                    unsigned seed = 1);

}  // namespace texture
}  // namespace wrinkle
