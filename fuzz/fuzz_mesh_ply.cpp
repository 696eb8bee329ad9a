// PLY control meshes → read_control_mesh (validation included), then a limit surface from
// what was accepted, evaluated at every face's corners and center (fuzz_file_common.hpp).
#include "fuzz_file_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return wrinkle::fuzz::fuzz_mesh(data, size, ".ply");
}
