// Internal: write a file through a temporary file in the same folder and a rename, so that a
// failed or interrupted write never leaves a partial file at `path`.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>

namespace wrinkle::detail {

/// Calls write(tmp_path), then renames tmp_path to path. If write throws, or the rename
/// fails, the temporary file is removed; write's exception propagates, a rename failure is
/// thrown as E(path + ": cannot replace the file").
template <class E, class Write>
void write_atomically(const std::string& path, Write write) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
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
