// Solid textures (formulas in include/wrinkle/texture/solid.hpp).
#include "wrinkle/texture/solid.hpp"

#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "../bump/detail/gradient_noise.hpp"
#include "../core/detail/validate.hpp"
#include "wrinkle/surface/surface.hpp"

namespace wrinkle::texture {

namespace {

// 3-D gradient noise (src/bump/detail/gradient_noise.hpp) in Eigen's vectors.
class Noise3 {
 public:
  explicit Noise3(std::uint32_t seed) { detail::make_noise_tables<3>(seed, perm_, grad_); }

  SolidSample eval(const Vec3& x) const {
    const detail::NoiseSample<3> n = detail::gradient_noise<3>(perm_, grad_, {x.x(), x.y(), x.z()});
    SolidSample r;
    r.value = n.value;
    r.gradient = Vec3(n.gradient[0], n.gradient[1], n.gradient[2]);
    return r;
  }

 private:
  std::array<std::uint8_t, 512> perm_{};
  std::array<std::array<double, 3>, 256> grad_{};
};

class NoiseField final : public SolidField {
 public:
  NoiseField(const SolidParams& p) : p_(p), noise_(p.noise.seed) {}

  SolidSample sum(const Vec3& x, bool absolute) const {
    SolidSample r;
    double f = p_.noise.frequency, a = 1.0;
    for (int k = 0; k < p_.noise.octaves; ++k) {
      // Per-octave offsets keep lattice points of different octaves apart.
      const Vec3 offset = (k + 1) * Vec3(0.31830988618, 0.61803398875, 0.41421356237) * 13.0;
      SolidSample n = noise_.eval(f * x + offset);
      if (absolute && n.value < 0) n.value = -n.value, n.gradient = -n.gradient;
      r.value += a * n.value;
      r.gradient += (a * f) * n.gradient;
      f *= p_.noise.lacunarity;
      a *= p_.noise.gain;
    }
    return r;
  }

  SolidSample eval(const Vec3& x) const override {
    switch (p_.kind) {
      case SolidKind::noise:
      case SolidKind::fbm:
        return sum(x, false);
      case SolidKind::turbulence:
        return sum(x, true);
      case SolidKind::marble: {
        const SolidSample t = sum(x, true);
        const double phase = p_.stripes * x.x() + p_.turbulence * t.value;
        const double c = std::cos(phase);
        return {0.5 + 0.5 * std::sin(phase),
                0.5 * c * (p_.stripes * Vec3::UnitX() + p_.turbulence * t.gradient)};
      }
      case SolidKind::wood: {
        const SolidSample n = sum(x, false);
        const double rho = std::hypot(x.x(), x.y());
        const Vec3 drho = rho > 0 ? Vec3(x.x() / rho, x.y() / rho, 0) : Vec3::Zero();
        const double phase = kTwoPi * (p_.rings * rho + p_.turbulence * n.value);
        return {0.5 + 0.5 * std::sin(phase),
                (0.5 * std::cos(phase) * kTwoPi) * (p_.rings * drho + p_.turbulence * n.gradient)};
      }
      case SolidKind::checker: {
        // The parity of the cell-index sum: the xor of the three parities (no overflow).
        const long long s = detail::lattice_cell(std::floor(x.x() / p_.size)) ^
                            detail::lattice_cell(std::floor(x.y() / p_.size)) ^
                            detail::lattice_cell(std::floor(x.z() / p_.size));
        return {static_cast<double>(s & 1), Vec3::Zero()};
      }
    }
    return {};
  }

  std::string type() const override {
    static const char* names[] = {"noise", "fbm", "turbulence", "marble", "wood", "checker"};
    return names[static_cast<int>(p_.kind)];
  }

 private:
  SolidParams p_;
  Noise3 noise_;
};

}  // namespace

SolidFieldPtr make_solid_field(const SolidParams& p) {
  detail::require_positive("frequency", p.noise.frequency);
  detail::require_positive("lacunarity", p.noise.lacunarity);
  detail::require_finite("gain", p.noise.gain);
  detail::require_finite("stripes", p.stripes);
  detail::require_finite("turbulence", p.turbulence);
  detail::require_finite("rings", p.rings);
  detail::require_positive("size", p.size);
  detail::require_octaves(p.noise.octaves, 1, p.noise.frequency, p.noise.lacunarity, p.noise.gain);
  return std::make_shared<NoiseField>(p);
}

Vec3 solid_color(const SolidField& field, const Vec3& p, const Vec3& c0, const Vec3& c1) {
  const double t = std::clamp(field.eval(p).value, 0.0, 1.0);
  return (1 - t) * c0 + t * c1;
}

SolidDisplacement::SolidDisplacement(SolidFieldPtr field, double amplitude, SurfacePtr surface)
    : field_(std::move(field)), amplitude_(amplitude), surface_(std::move(surface)) {
  detail::require_finite("amplitude", amplitude);
  if (!field_) throw SpecError("field", "is null");
}

BumpSample SolidDisplacement::eval(double u, double v) const {
  if (!surface_)
    throw Error(
        "a solid displacement needs its surface: bind it (wrinkle::bind) before evaluating");
  const SurfaceSample s = surface_->eval(u, v);
  const SolidSample t = field_->eval(s.p);
  return {amplitude_ * t.value, amplitude_ * t.gradient.dot(s.p_u),
          amplitude_ * t.gradient.dot(s.p_v)};
}

DisplacementPtr SolidDisplacement::bound_to(const SurfacePtr& surface) const {
  return std::make_shared<SolidDisplacement>(field_, amplitude_, surface);
}

}  // namespace wrinkle::texture
