// Displacement specs (JSON) → make_displacement, then the bump and the displaced normals on a sphere.
#include <cstdint>
#include <string_view>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const wrinkle::SurfaceSet sphere =
      wrinkle::make_surface_set(R"({"type":"sphere","radius":1})");
  wrinkle::fuzz::guard([&] {
    const wrinkle::DisplacementPtr b = wrinkle::make_displacement(text);
    const wrinkle::DisplacementPtr bound = sphere.bump_for_face(b, 0);
    for (double u : {0.0, 0.3, 1.0})
      for (double v : {0.0, 0.6, 1.0}) {
        const wrinkle::BumpSample s = bound->eval(u, v);
        // A bump may be unbounded (a user formula 1/u), but a finite one must give a unit normal or NaN-free limit.
        if (std::isfinite(s.d) && std::isfinite(s.d_u) && std::isfinite(s.d_v) &&
            std::abs(s.d) < 1e3 && std::abs(s.d_u) < 1e6 && std::abs(s.d_v) < 1e6) {
          const wrinkle::Vec3 n = wrinkle::displaced_normal(sphere.face(0), *bound, u, v,
                                                            wrinkle::NormalMethod::first_order);
          wrinkle::fuzz::require(n.allFinite(), "first-order normal finite");
        }
      }
  });
  return 0;
}
