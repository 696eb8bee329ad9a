// glTF files (.gltf JSON with embedded buffers) → read_gltf, and the accepted geometry as mesh
// surfaces, exercised at every face's corners and center, and its MikkTSpace tangents.
#include "fuzz_file_common.hpp"
#include "fuzz_gltf_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return wrinkle::fuzz::fuzz_gltf(data, size, ".gltf");
}
