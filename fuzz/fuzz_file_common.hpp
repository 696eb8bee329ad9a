// File-based parsers read paths: each input is written to a per-process temporary file first.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_common.hpp"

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
