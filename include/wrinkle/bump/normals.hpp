// wrinkle/bump/normals.hpp — normals of the displaced surface p' = p + d n (docs/MATH.md §3).
//
// Differentiating p' = p + d n:   p'_u = p_u + d_u n + d n_u,   p'_v = p_v + d_v n + d n_v.
//
//   exact             normalize(p'_u × p'_v), n_u and n_v from the Weingarten equations
//   first_order       Blinn 1978, dropping d n_u and d n_v:
//                     normalize(n + (d_u (n × p_v) − d_v (n × p_u)) / J)
//   surface_gradient  Mikkelsen 2020: normalize(n − ∇_S d), ∇_S d = [p_u p_v] I⁻¹ (d_u, d_v)ᵀ;
//                     equal to first_order (a test shows agreement to 1e-14)
//   finite_difference central differences of p'(u, v) itself, step 1e-5 of the domain:
//                     the independent oracle (≈1e-9), for tests and benchmarks
//   none              the undisplaced n
//   course_printed    the course slides' n + d_u n × p_v + d_v n × p_u, kept only to show
//                     that it is wrong: the second sign is flipped and the 1/J is missing,
//                     so its error is O(ε), not O(ε²). On the plane with d = a v the true
//                     normal is ∝ (0, −a, 1); the printed formula gives (0, +a, 1).
//
// First-order error bound (docs/MATH.md §3.3). With the shape operator W (n_u = −W p_u,
// n_v = −W p_v; symmetric, W n = 0), p'_u = A q_u and p'_v = A q_v for A = I − d W and the
// first-order tangents q_u = p_u + d_u n, q_v = p_v + d_v n, so N' = cof(A) (q_u × q_v) =
// det(A) A⁻¹ (q_u × q_v) and, where det A = (1 − d k1)(1 − d k2) > 0, exactly
//     n'_exact ∝ n − A⁻¹ g,   n'_first ∝ n − g,   g = ∇_S d.
// Their tangent parts differ by δ = A⁻¹ g − g = d A⁻¹ W g; on the tangent plane
// Cayley–Hamilton gives A⁻¹ = (tr A − A) / det A, so δ = d ((1 − d tr W) W g + d W² g) / det A
// with tr W = 2H, det W = K — a few dot products, no solve. For m1 = n − g, m2 = m1 − δ:
// |m1 × m2|² = |δ|² + |g × δ|² and m1·m2 = 1 + |g|² + g·δ, both exact, so
//     tan ∠ = sqrt(|δ|² + |g × δ|²) / (1 + |g|² + g·δ),
// and since ∠ ≤ tan ∠ that value is returned as the bound: no atan in the batch loop (it
// vectorizes), bound/error = tan θ/θ ≈ 1 + θ²/3. Its leading term is |d| |W ∇_S d|: zero where
// ∇d = 0 or the surface is flat, and anisotropic (a bump sloping along a cylinder's axis has
// W g = 0 and no error at all). The direction matters: an earlier bound took |δ| ≤ |d| |W g| /
// (1 − |d| max|κ|) and the worst case of g·δ and g × δ, and was π near creases (|d| max|κ| ≥ 1
// without a fold) and 1.5·10⁵ times the error near the sphere's poles (W g ∥ g there).
// Where det A ≤ 0 (the offset surface folds and the exact normal turns over) or the angle
// exceeds 90° (denominator ≤ 0) the bound is π. Rounding allowances of 1e-10 relative and
// 2e-15 rad absolute are added, so the bound also covers the measured (computed) errors.
//
// Degenerate points (J = 0): every whole-surface function below returns the limit from
// the domain's interior (Richardson extrapolation from 1e-6 and 2e-6 of the domain
// inside, accurate to ≈1e-12), never NaN.
#pragma once

#include <array>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/core/names.hpp"
#include "wrinkle/core/threads.hpp"
#include "wrinkle/surface/frame.hpp"
#include "wrinkle/surface/surface.hpp"

namespace wrinkle {
inline namespace bump {

enum class NormalMethod {
  exact,
  first_order,
  surface_gradient,
  finite_difference,
  none,
  course_printed
};

/// The methods' names in specs, the CLI and Python.
inline constexpr NameTable<NormalMethod, 6> kNormalMethodNames{
    "normal method",
    {{{NormalMethod::exact, "exact"},
      {NormalMethod::first_order, "first-order"},
      {NormalMethod::surface_gradient, "surface-gradient"},
      {NormalMethod::finite_difference, "finite-difference"},
      {NormalMethod::none, "none"},
      {NormalMethod::course_printed, "course-printed"}}}};
/// "exact", "first-order", "surface-gradient", "finite-difference", "none", "course-printed".
constexpr std::string_view to_string(NormalMethod m) { return kNormalMethodNames.name(m); }
/// Inverse of to_string; throws SpecError("method", …) naming the accepted values.
NormalMethod parse_normal_method(std::string_view name);

// --- per-point formulas from a sample, its frame and a bump sample ------------------------
// These assume a non-degenerate frame; use the whole-surface functions at poles and apices.

/// normalize(p'_u × p'_v) with the Weingarten n_u, n_v.
Vec3 exact_normal(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b);
/// Blinn's first-order normal.
Vec3 first_order_normal(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b);
/// Mikkelsen's surface-gradient normal normalize(n − ∇_S d).
Vec3 surface_gradient_normal(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b);
/// The course's printed (wrong) formula, for demonstrations and tests.
Vec3 course_printed_normal(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b);
/// The surface gradient ∇_S d (tangent vector, model units per model unit).
Vec3 surface_gradient(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b);
/// Upper bound in radians on ∠(first-order, exact) (derivation above).
double first_order_error_bound(const SurfaceSample& s, const SurfaceFrame& f, const BumpSample& b);

// --- whole-surface functions (limits at degenerate points) --------------------------------

/// The displaced point p + d n.
Vec3 displaced_point(const Surface& surface, const Displacement& bump, double u, double v);
/// The unit normal of p + d n at (u, v) by `method`.
Vec3 displaced_normal(const Surface& surface, const Displacement& bump, double u, double v,
                      NormalMethod method);
/// Central differences of p' with step `step` × domain extent (the test oracle).
Vec3 finite_difference_normal(const Surface& surface, const Displacement& bump, double u, double v,
                              double step = 1e-5);
/// What the bound functions give on a shaded surface (Surface::shaded: triangle meshes with
/// vertex normals): NaN. The bound assumes n ⟂ p_u, p_v; a shading normal is not, and even
/// with d = 0 the exact normal is the facet's while the first-order one is the shading normal.
inline constexpr double kNoBound = std::numeric_limits<double>::quiet_NaN();

/// first_order_error_bound at (u, v), limit at degenerate points (kNoBound on a shaded surface).
double first_order_error_bound(const Surface& surface, const Displacement& bump, double u,
                               double v);

// --- batch -------------------------------------------------------------------------------

/// Which points displace_batch returns: the displaced p + d n, or the surface's own p (the
/// shading point of bump mapping, whose geometry stays undisplaced).
enum class PointMode { displaced, surface };

/// Displaced points and unit normals at every (u[i], v[i]): points[i] = p + d n (p itself for
/// `none` or PointMode::surface), normals[i] by `method`. Vectorized in chunks of kChunk;
/// either output may be empty to skip it. Sizes must match, and every u[i], v[i] must be finite
/// (ArgumentError naming the first that is not, otherwise).
void displace_batch(const Surface& surface, const Displacement& bump, std::span<const double> u,
                    std::span<const double> v, NormalMethod method, std::span<Vec3> points,
                    std::span<Vec3> normals, PointMode mode = PointMode::displaced,
                    const BatchSettings& settings = {});

/// The bumped normal over a pixel's footprint, for specular anti-aliasing (docs/MATH.md §5.2).
struct NormalSpread {
  Vec3 mean = Vec3::UnitZ();  ///< the unit mean normal n̄
  /// The normal's covariance, symmetric and tangent to n̄: xx, xy, xz, yy, yz, zz.
  std::array<double, 6> cov{};
  double length = std::numeric_limits<double>::quiet_NaN();  ///< GradientMoments::normal_length
};

/// The spread of the bumped normal over footprints[i] at (u[i], v[i]), normals[i] being the
/// bumped normal there (by any method). From the bump's gradient moments (mean ḡ, covariance
/// C): the first-order normal m(g) = normalize(n + d_u a + d_v b), a = (n × p_v)/J,
/// b = (p_u × n)/J, gives n̄ = normalize(normals[i] + m(ḡ) − m(g)) and the covariance
/// D C Dᵀ, D = (I − n̄n̄ᵀ)[a b]/|n + ḡ_u a + ḡ_v b|; with `curvature`, plus the surface's own
/// turning G Σ Gᵀ, G = (I − n̄n̄ᵀ)[n_u n_v], Σ the footprint's covariance. Degenerate points
/// (J = 0) keep their normal and no spread. Vectorized in chunks of kChunk.
void normal_spread_batch(const Surface& surface, const Displacement& bump,
                         std::span<const double> u, std::span<const double> v,
                         std::span<const Footprint> footprints, std::span<const Vec3> normals,
                         bool curvature, std::span<NormalSpread> out,
                         const BatchSettings& settings = {});

/// displace_batch and normal_spread_batch in one pass over the points, with the same results:
/// the points (may be empty) and normals by `method`, and each normal's spread over
/// footprints[i] into spreads[i]. One evaluation of the surface and the bump serves both.
/// Bit for bit the two calls' results, except that for NormalMethod::first_order (whose normals
/// are the spread's own m(g)) n̄ is m(ḡ) itself, which the two calls reach to rounding: the
/// means then agree to a few ulp and the covariances to about 1e-15 of their size.
void displace_spread_batch(const Surface& surface, const Displacement& bump,
                           std::span<const double> u, std::span<const double> v,
                           NormalMethod method, std::span<const Footprint> footprints,
                           bool curvature, std::span<Vec3> points, std::span<Vec3> normals,
                           std::span<NormalSpread> spreads, PointMode mode = PointMode::displaced,
                           const BatchSettings& settings = {});

/// NormalSpread's covariances and lengths as arrays, for loops over structures of arrays:
/// cov[j][i] is NormalSpread::cov[j] of point i, length[i] its length. Each pointer addresses
/// one double per point, owned by the caller.
struct NormalSpreadArrays {
  std::array<double*, 6> cov{};
  double* length = nullptr;
};

/// displace_spread_batch with the spreads as arrays, and with `means` receiving the mean
/// normals n̄ (what a renderer shades with) in place of the normals by `method`; the same values
/// as the NormalSpread form. `means` may alias nothing else.
void displace_spread_batch(const Surface& surface, const Displacement& bump,
                           std::span<const double> u, std::span<const double> v,
                           NormalMethod method, std::span<const Footprint> footprints,
                           bool curvature, std::span<Vec3> points, std::span<Vec3> means,
                           const NormalSpreadArrays& spreads, PointMode mode = PointMode::displaced,
                           const BatchSettings& settings = {});

/// first_order_error_bound at every (u[i], v[i]).
void first_order_error_bound_batch(const Surface& surface, const Displacement& bump,
                                   std::span<const double> u, std::span<const double> v,
                                   std::span<double> out, const BatchSettings& settings = {});

}  // namespace bump
}  // namespace wrinkle
