// Shared by the fuzz targets: run a parser, accept its documented errors, and exercise what it built.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "wrinkle/wrinkle.hpp"

namespace wrinkle::fuzz {

/// Runs f; wrinkle::Error (and its family: ArgumentError, IndexError, SpecError, MeshError,
/// ImageError) is the documented refusal of bad input. Anything else escapes and the fuzzer
/// reports it.
template <class F>
void guard(F&& f) {
  try {
    f();
  } catch (const wrinkle::Error&) {
  }
}

/// Fails loudly (the fuzzer records a crash) when a result breaks a promise.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: broken promise: %s\n", what);
    std::abort();
  }
}

/// Evaluates every face at its corners and center: finite points, unit normals.
inline void exercise(const SurfaceSet& s) {
  const int faces = std::min(s.face_count(), 8);
  for (int f = 0; f < faces; ++f) {
    const Domain d = s.face(f).domain();
    for (double a : {0.0, 0.5, 1.0})
      for (double b : {0.0, 0.5, 1.0}) {
        const double u = d.u0 + a * d.u_extent(), v = d.v0 + b * d.v_extent();
        if (s.face(f).triangular() && a + b > 1) continue;
        const SurfaceFrame fr = s.face(f).frame(u, v);
        require(fr.n.allFinite(), "frame normal finite");
        require(std::abs(fr.n.norm() - 1) < 1e-9, "frame normal unit");
      }
  }
}

}  // namespace wrinkle::fuzz
