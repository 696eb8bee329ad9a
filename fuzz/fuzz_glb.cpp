// Binary glTF (.glb) → read_gltf, as fuzz_gltf.cpp.
#include "fuzz_file_common.hpp"
#include "fuzz_gltf_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return wrinkle::fuzz::fuzz_gltf(data, size, ".glb");
}
