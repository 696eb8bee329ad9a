#include "wrinkle/core/version.hpp"

namespace wrinkle::core {

const char* version() { return WRINKLE_VERSION; }  // defined by src/CMakeLists.txt

}  // namespace wrinkle::core
