// wrinkle/bump/procedural.hpp — closed-form displacements and their combinations.
//
//   waves     a sin(2π fu u) sin(2π fv v)
//   gaussian  a exp(−((u−u0)² + (v−v0)²) / (2σ²))
//   noise     Σ_k a g^k N(f l^k (u, v) + offset_k), N = 2-D gradient noise with quintic
//             fade (C²), g = gain, l = lacunarity; analytic gradient. An octave whose
//             frequency f l^k is a whole number tiles [0,1]² seamlessly (lattice wraps).
//   constant  c
//   sum       Σ terms;   scale  s · bump
// FormulaDisplacement (bump/formula.hpp) takes any generic callable d(u, v).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "wrinkle/bump/displacement.hpp"

namespace wrinkle {
inline namespace bump {

class Waves final : public Displacement {
 public:
  Waves(double amplitude, double fu, double fv);
  BumpSample eval(double u, double v) const override;
  void eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const override;
  std::string type() const override { return "waves"; }
  /// In closed form for a Gaussian footprint: every product of sines is a sum of plane
  /// waves, each attenuated by exp(−½ kᵀ Σ k).
  GradientMoments gradient_moments(double u, double v, const Footprint& fp) const override;
  void gradient_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                              MomentsChunk& out) const override;
  /// One sincos for the samples and the moments.
  void eval_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                          BumpChunk& out, MomentsChunk& moments) const override;

 private:
  void moments(const double* u, const double* v, const Footprint* fp, int n, BumpChunk* samples,
               MomentsChunk& out) const;
  double a_, fu_, fv_;
};

class Gaussian final : public Displacement {
 public:
  Gaussian(double amplitude, double u0, double v0, double sigma);
  BumpSample eval(double u, double v) const override;
  std::string type() const override { return "gaussian"; }

 private:
  double a_, u0_, v0_, sigma_;
};

/// Parameters of fractal gradient noise.
struct NoiseParams {
  double amplitude = 1.0;
  double frequency = 4.0;  ///< lattice cells per unit of u and v at octave 0
  int octaves = 1;
  std::uint32_t seed = 0;
  double lacunarity = 2.0;  ///< frequency ratio between octaves
  double gain = 0.5;        ///< amplitude ratio between octaves
};

class Noise final : public Displacement {
 public:
  explicit Noise(const NoiseParams& params);
  BumpSample eval(double u, double v) const override;
  std::string type() const override { return "noise"; }
  /// Per octave, the noise as a stationary field: its gradient's mean over the footprint is
  /// the gradient at the point times exp(−κ t / 2), its variance E|∇N|² (1 − exp(−κ t)), t the
  /// footprint's variance in lattice cells and κ = E‖∇∇N‖² / E|∇N|², both measured once on
  /// this noise's own lattice; small footprints give the linearization, large ones the
  /// octave's whole variance and no mean.
  GradientMoments gradient_moments(double u, double v, const Footprint& fp) const override;

 private:
  /// One octave of unit gradient noise at (x, y): value and gradient (range about ±1).
  BumpSample lattice_noise(double x, double y, int period) const;
  /// Octave k (of lattice frequency f) at (u, v), unit amplitude: its lattice wrap (a whole f
  /// tiles) and offset applied; the gradient is in lattice units.
  BumpSample octave(int k, double f, double u, double v) const;

  struct OctaveStatistics {
    double gradient2 = 0, kappa = 0;  // E|∇N|², E‖∇∇N‖² / E|∇N|² of one unit octave
  };
  const OctaveStatistics& statistics() const;

  NoiseParams params_;
  std::shared_ptr<OctaveStatistics> stats_;  // measured on first use (once)
  std::shared_ptr<std::once_flag> stats_once_;
  // The tables of src/bump/detail/gradient_noise.hpp: lattice hashes and unit gradients.
  std::array<std::uint8_t, 512> perm_{};
  std::array<std::array<double, 2>, 256> grad_{};
};

class Constant final : public Displacement {
 public:
  explicit Constant(double value);
  BumpSample eval(double, double) const override { return {value_, 0, 0}; }
  GradientMoments gradient_moments(double, double, const Footprint&) const override { return {}; }
  std::string type() const override { return "constant"; }

 private:
  double value_;
};

class Sum final : public Displacement {
 public:
  explicit Sum(std::vector<DisplacementPtr> terms);
  BumpSample eval(double u, double v) const override;
  void eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const override;
  std::string type() const override { return "sum"; }
  /// The terms' means and covariances summed (the terms taken as uncorrelated).
  GradientMoments gradient_moments(double u, double v, const Footprint& fp) const override;
  void gradient_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                              MomentsChunk& out) const override;
  void eval_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                          BumpChunk& out, MomentsChunk& moments) const override;
  DisplacementPtr bound_to(const SurfacePtr& surface) const override;

 private:
  std::vector<DisplacementPtr> terms_;
};

class Scaled final : public Displacement {
 public:
  Scaled(double factor, DisplacementPtr bump);
  BumpSample eval(double u, double v) const override;
  void eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const override;
  std::string type() const override { return "scale"; }
  GradientMoments gradient_moments(double u, double v, const Footprint& fp) const override;
  void gradient_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                              MomentsChunk& out) const override;
  void eval_moments_chunk(const double* u, const double* v, const Footprint* fp, int n,
                          BumpChunk& out, MomentsChunk& moments) const override;
  double factor() const { return factor_; }
  DisplacementPtr bound_to(const SurfacePtr& surface) const override;

 private:
  double factor_;
  DisplacementPtr bump_;
};

}  // namespace bump
}  // namespace wrinkle
