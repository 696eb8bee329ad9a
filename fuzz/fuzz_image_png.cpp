// PNG files → read_image (libspng under our limits), then texture sampling of what was read.
#include "fuzz_common.hpp"
#include "fuzz_file_common.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  wrinkle::fuzz::limit_image_budget();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = wrinkle::fuzz::as_file(data, size, ".png");
  wrinkle::fuzz::guard([&] {
    const wrinkle::Image img = wrinkle::read_image(path);
    wrinkle::fuzz::require(
        img.width() >= 1 && img.height() >= 1 && img.channels() >= 1 && img.channels() <= 4,
        "image shape");
    const wrinkle::Texture t(img);
    const auto c = t.sample(0.3, 0.7, wrinkle::SamplerOptions{});
    wrinkle::fuzz::require(c.allFinite(), "PNG texels are finite");
  });
  return 0;
}
