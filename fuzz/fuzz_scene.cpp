// Scene JSON → make_scene; small scenes are also rendered (16 × 16, one thread).
#include <cstdint>
#include <string_view>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  wrinkle::fuzz::guard([&] {
    wrinkle::Scene s = wrinkle::make_scene(text);
    // Rendering cost grows with tessellation, captures and mirrors: render only what is cheap.
    long long work = 0;
    for (const auto& o : s.world.objects) {
      const long long nv = o.resolution_v ? o.resolution_v : o.resolution;
      work += static_cast<long long>(o.resolution) * nv * o.surface.face_count();
      if (o.material.reflection == wrinkle::Reflection::capture)
        work += 6LL * o.material.capture_size * o.material.capture_size * 64;
      if (o.material.reflection == wrinkle::Reflection::planar_mirror) work *= 2;
    }
    if (work > 20000 || s.world.objects.size() > 8) return;
    s.settings.width = s.settings.height = 16;
    s.settings.threads = 1;
    const wrinkle::Image img = wrinkle::render(s);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x)
        for (int c = 0; c < 4; ++c)
          wrinkle::fuzz::require(!std::isnan(img.at(x, y, c)), "no NaN in a render");
  });
  return 0;
}
