// wrinkle/texture/sampler.hpp — texture lookups as in OpenGL (4.6 core, §8.14).
//
// Texel (i, j) of a w × h level has its center at ((i + ½)/w, (j + ½)/h). Wrap modes map an
// integer texel index i into [0, n): repeat i mod n; clamp-to-edge clamp(i, 0, n − 1);
// mirrored-repeat (n − 1) − |(i mod 2n) − n| … written as in the spec, mirror(a) = a ≥ 0 ? a : −1 − a.
// Filters: nearest (texel ⌊s w⌋), bilinear (the four texels around s w − ½ with weights
// α = frac(s w − ½)), trilinear (bilinear on levels ⌊λ⌋ and ⌊λ⌋ + 1, blended by frac λ).
// The level of detail for a footprint is λ = log2 ρ, ρ = max(|∂(s,t)/∂x|, |∂(s,t)/∂y|) in
// level-0 texels (the spec's scale factor), clamped to the mip chain.
//
// Mipmaps are built in linear space (convert sRGB images with srgb_to_linear first, or pass
// srgb = true) by an area-weighted box filter: each texel of level k + 1 (size ⌊w/2⌋ × ⌊h/2⌋,
// at least 1) averages the level-k texels under its footprint, weighted by overlap — exact for
// even sizes and still a partition of unity for odd ones.
#pragma once

#include <vector>

#include "wrinkle/core/names.hpp"
#include "wrinkle/texture/image.hpp"

namespace wrinkle {
inline namespace texture {

enum class Wrap { repeat, clamp_to_edge, mirrored_repeat };
enum class Filter { nearest, bilinear, trilinear };
inline constexpr NameTable<Wrap, 3> kWrapNames{"wrap mode",
                                               {{{Wrap::repeat, "repeat"},
                                                 {Wrap::clamp_to_edge, "clamp-to-edge"},
                                                 {Wrap::mirrored_repeat, "mirrored-repeat"}}}};
inline constexpr NameTable<Filter, 3> kFilterNames{"filter",
                                                   {{{Filter::trilinear, "trilinear"},
                                                     {Filter::bilinear, "bilinear"},
                                                     {Filter::nearest, "nearest"}}}};

struct SamplerOptions {
  Wrap wrap_s = Wrap::repeat, wrap_t = Wrap::repeat;
  Filter filter = Filter::bilinear;
};

/// An affine map of texture coordinates, (s, t) ↦ A (s, t) + b, applied before a lookup
/// (glTF's KHR_texture_transform, turned into wrinkle's convention by scene/gltf.hpp).
struct TextureTransform {
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  Vec2 b = Vec2::Zero();
  Vec2 apply(const Vec2& st) const { return A * st + b; }
  /// A footprint ∂(s, t)/∂x is mapped by the linear part only.
  Vec2 apply_linear(const Vec2& d) const { return A * d; }
  bool identity() const { return A.isIdentity(0) && b.isZero(0); }
};

/// A texel index wrapped into [0, n) by `wrap`.
int wrap_index(int i, int n, Wrap wrap);

class Texture {
 public:
  /// Builds the mip chain of `image`; with srgb, channels 0–2 are decoded to linear first.
  explicit Texture(const Image& image, bool srgb = false);

  int levels() const { return static_cast<int>(levels_.size()); }
  const Image& level(int k) const { return levels_[static_cast<std::size_t>(k)]; }

  /// Sample at (s, t) on mip level `lod` (fractional for trilinear; nearest/bilinear use
  /// the nearest level ⌊lod + ½⌋ ... as GL's NEAREST_MIPMAP modes would; lod 0 by default).
  Eigen::Vector4d sample(double s, double t, const SamplerOptions& options, double lod = 0) const;
  /// Sample with the level of detail of the footprint ∂(s,t)/∂x, ∂(s,t)/∂y.
  Eigen::Vector4d sample(double s, double t, const Vec2& dst_dx, const Vec2& dst_dy,
                         const SamplerOptions& options) const;
  /// λ for a footprint, unclamped (log2 of the footprint in level-0 texels).
  double lod(const Vec2& dst_dx, const Vec2& dst_dy) const;

 private:
  Eigen::Vector4d bilinear(const Image& img, double s, double t, const SamplerOptions& o) const;
  Eigen::Vector4d nearest(const Image& img, double s, double t, const SamplerOptions& o) const;
  std::vector<Image> levels_;
};

/// One level of the box-filtered mip chain: ⌊w/2⌋ × ⌊h/2⌋ (at least 1 × 1).
Image downsample(const Image& image);

}  // namespace texture
}  // namespace wrinkle
