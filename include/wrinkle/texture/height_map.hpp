// wrinkle/texture/height_map.hpp — a displacement from a height image, C¹ with analytic derivatives.
//
// d(u, v) = a · h(u, v), h the bicubic Catmull-Rom interpolation (Keys, a = −½) of one channel
// of the image, texel centres at ((i + ½)/w, (j + ½)/h) as in OpenGL, wrapped per `wrap`:
//   x = u w − ½, i = ⌊x⌋, f = x − i,  h = Σ_m Σ_n K(f − m) K(g − n) H[i + m, j + n],  m, n ∈ {−1 … 2}
// K is C¹ (its derivative is continuous, its second derivative jumps at texel centres), so
//   d_u = a w Σ K'(f − m) K(g − n) H,   d_v = a h Σ K(f − m) K'(g − n) H    exactly.
#pragma once

#include <string>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/texture/image.hpp"
#include "wrinkle/texture/sampler.hpp"

namespace wrinkle {

class HeightMap final : public Displacement {
 public:
  HeightMap(Image image, double amplitude, Wrap wrap = Wrap::repeat, int channel = 0);
  BumpSample eval(double u, double v) const override;
  std::string type() const override { return "image"; }

 private:
  Image image_;
  double amplitude_;
  Wrap wrap_;
  int channel_;
};

}  // namespace wrinkle
