// OFF control meshes → read_control_mesh (validation included), then a limit surface
// from what was accepted, evaluated at every face's centre.
#include "fuzz_common.hpp"
#include "fuzz_file_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = wrinkle::fuzz::as_file(data, size, ".off");
  wrinkle::fuzz::guard([&] {
    const wrinkle::ControlMesh m = wrinkle::read_control_mesh(path);
    if (m.face_count() > 64 || m.vertex_count() > 256) return;  // keep each execution short
    wrinkle::SubdivisionOptions o;
    o.level = 4;
    wrinkle::SurfaceSet s;
    s.subdivision = wrinkle::make_subdivision_surface(m, o);
    for (int f = 0; f < s.subdivision->face_count(); ++f) s.faces.push_back(s.subdivision->face(f));
    wrinkle::fuzz::exercise(s);
  });
  return 0;
}
