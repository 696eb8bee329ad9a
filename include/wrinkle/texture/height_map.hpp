// wrinkle/texture/height_map.hpp — a displacement from a height image, C¹ with analytic derivatives.
//
// d(u, v) = a · h(u, v), h the bicubic Catmull-Rom interpolation (Keys, a = −½) of one channel
// of the image, texel centers at ((i + ½)/w, (j + ½)/h) as in OpenGL, wrapped per `wrap`:
//   x = u w − ½, i = ⌊x⌋, f = x − i,  h = Σ_m Σ_n K(f − m) K(g − n) H[i + m, j + n],  m, n ∈ {−1 … 2}
// K is C¹ (its derivative is continuous, its second derivative jumps at texel centers), so
//   d_u = a w Σ K'(f − m) K(g − n) H,   d_v = a h Σ K(f − m) K'(g − n) H    exactly.
// Texture coordinates are the surface's domain-normalized parameters, the one convention of
// every image lookup (albedo textures, normal maps, bakes): (s, t) = ((u − u0)/(u1 − u0),
// (v − v0)/(v1 − v0)), so the image covers the whole domain; d_u and d_v carry the factors
// 1/(u1 − u0), 1/(v1 − v0). Bound to a surface (bound_to) it takes that surface's domain;
// unbound, or on a [0, 1]² domain, (s, t) = (u, v).
#pragma once

#include <string>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/texture/image.hpp"
#include "wrinkle/texture/sampler.hpp"

namespace wrinkle {
inline namespace texture {

class HeightMap final : public Displacement {
 public:
  HeightMap(Image image, double amplitude, Wrap wrap = Wrap::repeat, int channel = 0);
  BumpSample eval(double u, double v) const override;
  std::string type() const override { return "image"; }
  /// A copy over `surface`'s domain; nullptr (use as is) when that domain is [0, 1]².
  DisplacementPtr bound_to(const SurfacePtr& surface) const override;

 private:
  std::shared_ptr<const Image> image_;  // shared by bound copies
  double amplitude_;
  Wrap wrap_;
  int channel_;
  Domain domain_;
};

}  // namespace texture
}  // namespace wrinkle
