// Internal: write a file through a temporary file in the same folder and a rename, so that a
// failed or interrupted write never leaves a partial file at `path` (core/file.hpp).
#pragma once

#include <atomic>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace wrinkle::detail {

/// "<path>.tmp-<pid>-<n>": unique per process and call, so concurrent writers of one path
/// (threads or processes) never share a temporary file.
inline std::string temporary_path(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
}

/// Calls write(tmp_path), then renames tmp_path to path. If write throws, or the rename
/// fails, the temporary file is removed; write's exception propagates, a rename failure is
/// thrown as E(path + ": cannot replace the file").
template <class E, class Write>
void write_atomically(const std::string& path, Write write) {
  const std::string tmp = temporary_path(path);
  try {
    write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw E(path + ": cannot replace the file");
  }
}

}  // namespace wrinkle::detail
