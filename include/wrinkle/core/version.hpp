// wrinkle/core/version.hpp — the library's version, from CMake's project(VERSION) (the one
// place it is written); the CLI's --version and Python's wrinkle.__version__ report it.
#pragma once

namespace wrinkle {
inline namespace core {

/// "MAJOR.MINOR.PATCH" of the library this program linked.
const char* version();

}  // namespace core
}  // namespace wrinkle
