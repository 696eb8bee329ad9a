// File-based parsers read paths: each input is written to a per-process temporary file first.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace wrinkle::fuzz {

/// Writes the input to /tmp/wrinkle-fuzz-<pid><suffix> and returns the path (reused per process).
inline std::string as_file(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const std::string path = "/tmp/wrinkle-fuzz-" + std::to_string(::getpid()) + suffix;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace wrinkle::fuzz
