// Internal: parameter checks shared by the constructors; they throw SpecError naming the
// parameter, and spec.cpp prefixes the JSON path.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "wrinkle/core/error.hpp"

namespace wrinkle::detail {

/// A double as %.17g would print it.
inline std::string num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

inline void require_finite(const char* field, double x) {
  if (!std::isfinite(x)) throw SpecError(field, "must be a finite number, got " + num(x));
}

inline void require_positive(const char* field, double x) {
  require_finite(field, x);
  if (!(x > 0)) throw SpecError(field, "must be positive, got " + num(x));
}

}  // namespace wrinkle::detail
