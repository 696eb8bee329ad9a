// wrinkle/raster/rasterizer.hpp — triangle rasterization by the OpenGL rules.
//
//   1. Triangles arrive in clip coordinates (x, y, z, w). A triangle with a non-finite coordinate
//      is skipped. It is clipped against all six planes −w ≤ x, y, z ≤ w (Sutherland–Hodgman in
//      homogeneous space, so a triangle crossing the near plane keeps its visible part and huge
//      coordinates are cut down before any division); every clipped vertex carries its
//      barycentric weights with respect to the original triangle. Near and far go first; a
//      triangle with a vertex beyond 1e12 viewport widths after them is skipped, because no
//      double-precision clip can place its intersections to a pixel. An optional user clip
//      plane (glClipPlane, given in clip coordinates: dot(plane, p) ≥ 0 is kept) comes third.
//   2. Window coordinates: x_w = (x/w + 1) W/2, y_w = (y/w + 1) H/2 (origin bottom-left, y up),
//      z_w = (z/w + 1)/2 ∈ [0, 1]; pixel (i, j) has its center at (i + ½, j + ½).
//   3. Coverage by edge functions on window coordinates snapped to 1/256 pixel, in exact
//      64-bit integer arithmetic, so that an edge shared by two triangles is decided identically
//      from both sides: every pixel center is covered once. Centers exactly on an edge belong to
//      the triangle for which that edge is a top or a left edge (top-left rule, y up: an edge
//      is "top" if horizontal with the interior below, "left" if the interior is to its right
//      going down). Back faces (clockwise in window coordinates) are skipped when culling.
//   4. Each covered pixel gets z_w interpolated linearly in window space and perspective-correct
//      barycentrics b_i = (λ_i / w_i) / Σ_j λ_j / w_j of the *original* triangle's vertices; the
//      screen weights λ come from the unsnapped window coordinates (coverage alone is snapped).
//   5. Multisampling (samples 2, 4 or 8): coverage is decided at each sample of the standard
//      pattern (sample_positions) by the same edge functions and top-left rule; a pixel with
//      any covered sample gets one fragment, with its depth and weights at the pixel center
//      (as GL without sample shading) and the mask of its covered samples.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "wrinkle/raster/camera.hpp"

namespace wrinkle {
inline namespace raster {

struct Fragment {
  int x, y;           ///< pixel
  double depth;       ///< z_w in [0, 1]
  Vec3 bary;          ///< perspective-correct barycentrics of the original vertices (sum 1)
  bool front;         ///< counter-clockwise in window coordinates
  unsigned mask = 1;  ///< bit k: sample k covered (1 at one sample per pixel: the center)
};

struct RasterOptions {
  int width = 0, height = 0;
  bool cull_back = false;
  std::optional<Vec4>
      clip_plane;   ///< in clip coordinates; points with dot(plane, p) < 0 are cut away
  int samples = 1;  ///< 1, 2, 4 or 8 coverage samples per pixel
};

/// The standard sample positions of `samples` (1, 2, 4 or 8) per pixel, from the pixel's
/// lower-left corner, in sample order; every one a multiple of 1/16 pixel. 1: the center;
/// 4: (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875). ArgumentError otherwise.
std::vector<Vec2> sample_positions(int samples);

/// Rasterizes one triangle; `emit` is called once per covered pixel, only for pixels inside the
/// viewport. Throws ArgumentError for a viewport outside 1 … 16384 or a sample count not 1, 2, 4
/// or 8.
void rasterize_triangle(const Vec4 (&clip)[3], const RasterOptions& options,
                        const std::function<void(const Fragment&)>& emit);

}  // namespace raster
}  // namespace wrinkle
