// wrinkle/texture/solid.hpp — solid (3-D) textures T(s, t, r) with analytic gradients.
//
// A solid texture is a scalar field over object space; the object is "sculpted from a block"
// whose volume it colors, and a displacement a·T(p(u, v)) differentiates by the chain rule:
//   d_u = a ∇T·p_u,   d_v = a ∇T·p_v          (SolidDisplacement, exact — no finite differences)
// Fields (Perlin 2002 gradient noise N with quintic fade, C², analytic gradient):
//   noise       N(f p)
//   fbm         Σ_k g^k N(f l^k p)
//   turbulence  Σ_k g^k |N(f l^k p)|         (gradient undefined on N = 0, a null set)
//   marble      ½ + ½ sin(f x + a · turbulence(p))
//   wood        ½ + ½ sin(2π (rings · sqrt(x² + y²) + a · fbm(p)))   (axis z; ∇ of the radius is 0 on the axis)
//   checker     ((⌊x/s⌋ + ⌊y/s⌋ + ⌊z/s⌋) mod 2) — piecewise constant: gradient 0, jumps on cell faces
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/core/names.hpp"
#include "wrinkle/core/types.hpp"

namespace wrinkle {
inline namespace texture {

struct SolidSample {
  double value = 0;
  Vec3 gradient = Vec3::Zero();
};

class SolidField {
 public:
  virtual ~SolidField() = default;
  virtual SolidSample eval(const Vec3& p) const = 0;
  virtual std::string type() const = 0;
};
using SolidFieldPtr = std::shared_ptr<const SolidField>;

/// Parameters shared by the noise-based fields.
struct SolidNoiseParams {
  double frequency = 1.0;
  int octaves = 1;
  std::uint32_t seed = 0;
  double lacunarity = 2.0;
  double gain = 0.5;
};

enum class SolidKind { noise, fbm, turbulence, marble, wood, checker };
inline constexpr NameTable<SolidKind, 6> kSolidKindNames{"solid texture",
                                                         {{{SolidKind::noise, "noise"},
                                                           {SolidKind::fbm, "fbm"},
                                                           {SolidKind::turbulence, "turbulence"},
                                                           {SolidKind::marble, "marble"},
                                                           {SolidKind::wood, "wood"},
                                                           {SolidKind::checker, "checker"}}}};

struct SolidParams {
  SolidKind kind = SolidKind::noise;
  SolidNoiseParams noise;
  double stripes = 4.0;     ///< marble: frequency f of the sine along x
  double turbulence = 1.0;  ///< marble/wood: amplitude a of the perturbation
  double rings = 8.0;       ///< wood: rings per unit radius
  double size = 0.25;       ///< checker: cell size s
};

/// A field of the kinds above; throws SpecError naming a bad parameter.
SolidFieldPtr make_solid_field(const SolidParams& params);

/// Lerp between two colors by a field value clamped to [0, 1] (solid textures as color).
Vec3 solid_color(const SolidField& field, const Vec3& p, const Vec3& c0, const Vec3& c1);

/// a·T(p(u, v)) on one surface, by the chain rule.
class SolidDisplacement final : public Displacement {
 public:
  SolidDisplacement(SolidFieldPtr field, double amplitude, SurfacePtr surface);
  BumpSample eval(double u, double v) const override;
  std::string type() const override { return "solid"; }
  DisplacementPtr bound_to(const SurfacePtr& surface) const override;

 private:
  SolidFieldPtr field_;
  double amplitude_;
  SurfacePtr surface_;
};

}  // namespace texture
}  // namespace wrinkle
