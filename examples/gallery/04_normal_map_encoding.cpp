// 04 — The normal map itself: tangent-space normals encoded as color, rgb = (n + 1)/2, the
// familiar purple (flat texels are (0.5, 0.5, 1)). Left: OpenGL convention (+Y up, green grows
// towards +v); right: DirectX (green flipped). Red and blue are identical, green is mirrored.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv, 256);
  const SurfacePtr plane = make_surface(R"({"type":"plane"})");
  const DisplacementPtr bump = make_displacement(R"({"type":"sum","terms":[
      {"type":"waves","amplitude":0.004,"fu":3,"fv":2},
      {"type":"gaussian","amplitude":0.04,"u0":0.5,"v0":0.5,"sigma":0.12}]})");
  BakeOptions bo;
  bo.width = bo.height = a.size;
  const Image gl = bake_normal_map(*plane, bump, bo);
  bo.convention = NormalMapConvention::directx;
  const Image dx = bake_normal_map(*plane, bump, bo);
  double worst_r = 0, worst_g = 0, worst_b = 0, mean_b = 0, mean_r = 0;
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      worst_r = std::max(worst_r, static_cast<double>(std::abs(gl.at(x, y, 0) - dx.at(x, y, 0))));
      worst_g = std::max(worst_g, std::abs(gl.at(x, y, 1) - (1.0 - dx.at(x, y, 1))));
      worst_b = std::max(worst_b, static_cast<double>(std::abs(gl.at(x, y, 2) - dx.at(x, y, 2))));
      mean_b += gl.at(x, y, 2), mean_r += gl.at(x, y, 0);
    }
  mean_b /= a.size * a.size, mean_r /= a.size * a.size;
  Checks check;
  check(worst_r == 0 && worst_b == 0, "red and blue are the same in both conventions");
  check(worst_g < 1e-6, "DirectX green is 1 - OpenGL green (" + fmt("%.1e", worst_g) + ")");
  check(mean_b > 0.9 && std::abs(mean_r - 0.5) < 0.05,
        "mostly purple-blue: mean b " + fmt("%.3f", mean_b) + ", mean r " + fmt("%.3f", mean_r));
  // North of the dome (+v) the height falls with v: the normal n − ∇d leans to +v, green > 0.5.
  const double g_north = gl.at(a.size / 2, a.size / 2 + a.size / 8, 1);
  check(g_north > 0.55, "OpenGL: on the dome's north flank the normal leans to +v, green > 0.5 (" +
                            fmt("%.3f", g_north) + ")");
  save(a, "04_normal_map_encoding", hstack({gl, dx}), "The normal map itself: OpenGL and DirectX",
       "Tangent-space normals as color, rgb = (n + 1)/2, of a Gaussian dome on gentle waves. Left "
       "OpenGL (+Y), right "
       "DirectX (green flipped).",
       {{"max |dR|", fmt("%.1e", worst_r)},
        {"max |G_gl - (1 - G_dx)|", fmt("%.1e", worst_g)},
        {"mean B", fmt("%.3f", mean_b)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "04_normal_map_encoding: error: %s\n", e.what());
  return 1;
}
