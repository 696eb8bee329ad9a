// Surface specs (JSON) → make_surface_set, then evaluation at a few points, corners included.
#include <cstdint>
#include <string_view>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  wrinkle::fuzz::guard([&] {
    const wrinkle::SurfaceSet s = wrinkle::make_surface_set(text);
    wrinkle::fuzz::exercise(s);
  });
  return 0;
}
