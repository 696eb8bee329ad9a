// File-based parsers read paths: each input is written to a per-process temporary file first.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

#include "fuzz_common.hpp"

namespace wrinkle::fuzz {

/// The folder for the per-process input file: memory-backed /dev/shm where there is one (on a
/// disk-backed /tmp, writing and truncating the file each execution cost the mesh targets more
/// than half their time in ext4 and the block layer), else $TMPDIR, else /tmp.
inline const std::string& scratch_folder() {
  static const std::string folder = [] {
    if (::access("/dev/shm", W_OK | X_OK) == 0) return std::string("/dev/shm");
    const char* t = std::getenv("TMPDIR");
    return std::string(t && *t ? t : "/tmp");
  }();
  return folder;
}

/// Writes the input to <scratch>/wrinkle-fuzz-<pid><suffix> and returns the path (reused per
/// process).
inline std::string as_file(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const std::string path =
      scratch_folder() + "/wrinkle-fuzz-" + std::to_string(::getpid()) + suffix;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

/// Image targets: a compressed image of a few hundred bytes may declare (and legitimately
/// decode to) as many texels as the budget allows, so each such input would spend its time
/// filling up to 256 MiB. The budget check is what is under test, not memset: images are
/// held to 1 MiB here.
inline void limit_image_budget() {
  set_memory_budget(std::min<std::size_t>(memory_budget(), std::size_t{1} << 20));
}

}  // namespace wrinkle::fuzz

namespace wrinkle::fuzz {

/// The body of the mesh targets: read a control mesh of any format; small accepted meshes
/// become limit surfaces whose faces are exercised.
inline int fuzz_mesh(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const std::string path = as_file(data, size, suffix);
  guard([&] {
    const ControlMesh m = read_control_mesh(path);
    if (m.face_count() > 64 || m.vertex_count() > 256) return;  // keep each execution short
    SubdivisionOptions o;
    o.level = 4;
    SurfaceSet s;
    s.subdivision = make_subdivision_surface(m, o);
    for (int f = 0; f < s.subdivision->face_count(); ++f) s.faces.push_back(s.subdivision->face(f));
    exercise(s);
  });
  return 0;
}

}  // namespace wrinkle::fuzz
