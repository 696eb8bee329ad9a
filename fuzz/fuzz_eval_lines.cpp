// `wrinkle eval` input lines ("u v" and "face u v") → read_points, then evaluation of what they
// name on a torus and on a Catmull–Clark cube (faces and parameters as the CLI passes them).
#include <cstdint>
#include <sstream>
#include <string>

#include "../apps/commands/point_input.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const wrinkle::SurfaceSet torus =
      wrinkle::make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  static const wrinkle::SurfaceSet cube = wrinkle::make_surface_set(
      R"({"type":"subdivision","mesh":")" WRINKLE_FUZZ_DATA R"(/cube.obj"})");
  static const wrinkle::DisplacementPtr waves =
      wrinkle::make_displacement(R"({"type":"waves","amplitude":0.01,"fu":4,"fv":3})");
  for (bool with_face : {false, true}) {
    wrinkle::fuzz::guard([&] {
      std::istringstream in(text);
      const wrinkle::cli::InputPoints p = wrinkle::cli::read_points(in, "<fuzz>", with_face);
      if (p.u.size() > 4096) return;
      const wrinkle::SurfaceSet& s = with_face ? cube : torus;
      std::vector<wrinkle::Vec3> points(p.u.size()), normals(p.u.size());
      wrinkle::displace_batch(s, waves, p.face, p.u, p.v, wrinkle::NormalMethod::exact, points,
                              normals);
      for (std::size_t k = 0; k < normals.size(); ++k) {
        wrinkle::fuzz::require(points[k].allFinite(), "eval point finite");
        wrinkle::fuzz::require(normals[k].allFinite() && std::abs(normals[k].norm() - 1) < 1e-9,
                               "eval normal unit");
      }
    });
  }
  return 0;
}
