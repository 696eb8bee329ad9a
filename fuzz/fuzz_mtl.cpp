// MTL material libraries → read_mtl: what is accepted has finite colors in range, textures
// with names and finite transforms.
#include <cmath>

#include "fuzz_file_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wrinkle;
  const std::string path = fuzz::as_file(data, size, ".mtl");
  fuzz::guard([&] {
    for (const MtlMaterial& m : read_mtl(path)) {
      fuzz::require(m.Kd.allFinite() && (m.Kd.array() >= 0).all(), "Kd finite, not negative");
      fuzz::require(m.Ks.allFinite() && (m.Ks.array() >= 0).all(), "Ks finite, not negative");
      fuzz::require(m.d >= 0 && m.d <= 1 && m.Ns >= 0 && std::isfinite(m.Ns), "d and Ns in range");
      for (const auto* t : {&m.map_Kd, &m.bump, &m.norm})
        if (*t)
          fuzz::require(!(*t)->file.empty() && (*t)->transform.A.allFinite() &&
                            (*t)->transform.b.allFinite() && std::isfinite((*t)->bump_multiplier),
                        "a texture has a file and a finite transform");
    }
  });
  return 0;
}
