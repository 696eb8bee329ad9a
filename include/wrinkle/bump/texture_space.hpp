// wrinkle/bump/texture_space.hpp — a displacement given in texture space d(s, t) on one face
// (of a subdivision surface or a triangle mesh), as a function of that face's (u, v):
//   d(u, v) = h(s(u, v), t(u, v)),   d_u = h_s s_u + h_t t_u,   d_v = h_s s_v + h_t t_v
// with (s, t) and their derivatives from the face's texture coordinates (exact chain rule).
#pragma once

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/surface/subdivision.hpp"

namespace wrinkle {
inline namespace bump {

class TextureSpaceDisplacement final : public Displacement {
 public:
  /// Throws ArgumentError if `face` has no texture coordinates.
  TextureSpaceDisplacement(DisplacementPtr bump, SurfacePtr face);
  BumpSample eval(double u, double v) const override;
  std::string type() const override { return "texture-space"; }
  /// The footprint mapped to (s, t) and the moments back by the chain rule.
  GradientMoments gradient_moments(double u, double v, const Footprint& fp) const override;

 private:
  DisplacementPtr bump_;
  SurfacePtr face_;
};

}  // namespace bump
}  // namespace wrinkle
