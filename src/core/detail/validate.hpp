// Internal: parameter checks shared by the constructors; they throw SpecError naming the
// parameter, and spec.cpp prefixes the JSON path.
#pragma once

#include <charconv>
#include <cmath>
#include <sstream>
#include <string>

#include "wrinkle/core/error.hpp"
#include "wrinkle/core/limits.hpp"

namespace wrinkle::detail {

/// A double as the shortest text that reads back as it ("0.05", "-1", "1e+40"): the one number
/// format of every message.
inline std::string num(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// Parameters are held to the range of core/limits.hpp (kMaxMagnitude, kMinPositive): a
// sphere of radius 1e100 overflowed E G − F² and lost its normal (found by fuzzing).
inline bool in_range(double x) { return std::isfinite(x) && std::abs(x) <= kMaxMagnitude; }

inline void require_finite(const char* field, double x) {
  if (!std::isfinite(x)) throw SpecError(field, "must be a finite number, got " + num(x));
  if (!in_range(x)) throw SpecError(field, "must have magnitude at most 1e30, got " + num(x));
}

inline void require_positive(const char* field, double x) {
  require_finite(field, x);
  if (!(x > 0)) throw SpecError(field, "must be positive, got " + num(x));
  if (x < kMinPositive) throw SpecError(field, "must be at least 1e-30, got " + num(x));
}

/// Octave sums (noise, fbm, turbulence): the last octave's frequency f·lacunarity^(octaves−1)
/// and weight |amplitude|·|gain|^(octaves−1) must stay in range too.
inline void require_octaves(int octaves, double amplitude, double frequency, double lacunarity,
                            double gain) {
  if (octaves < 1 || octaves > 16)
    throw SpecError("octaves",
                    "must be a whole number from 1 to 16, got " + std::to_string(octaves));
  const double k = octaves - 1;
  if (!(std::log10(frequency) + k * std::log10(lacunarity) <= 30))
    throw SpecError("lacunarity",
                    "frequency × lacunarity^(octaves − 1) must be at most 1e30, got " +
                        num(frequency) + " × " + num(lacunarity) + "^" +
                        std::to_string(octaves - 1));
  if (amplitude != 0 && gain != 0 &&
      !(std::log10(std::abs(amplitude)) + k * std::log10(std::abs(gain)) <= 30))
    throw SpecError("gain", "|amplitude| × |gain|^(octaves − 1) must be at most 1e30, got " +
                                num(amplitude) + " × " + num(gain) + "^" +
                                std::to_string(octaves - 1));
}

/// Every coordinate finite and within kMaxMagnitude.
template <class V>
bool in_range(const V& p) {
  for (int i = 0; i < p.size(); ++i)
    if (!in_range(p[i])) return false;
  return true;
}

}  // namespace wrinkle::detail
