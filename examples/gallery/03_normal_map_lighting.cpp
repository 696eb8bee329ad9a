// 03 — A normal map lit from the left and from the right (the seed's pair of figures). Four
// domes are baked into a tangent-space normal map (OpenGL convention); a flat square with only
// that map shows them raised: lit from the left their left flanks are bright, lit from the
// right the right flanks are — geometry never changes, only the normals read from the map.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  const SurfacePtr plane = make_surface(R"({"type":"plane"})");
  const DisplacementPtr domes = make_displacement(R"({"type":"sum","terms":[
      {"type":"gaussian","amplitude":0.03,"u0":0.3,"v0":0.3,"sigma":0.08},
      {"type":"gaussian","amplitude":0.03,"u0":0.7,"v0":0.3,"sigma":0.08},
      {"type":"gaussian","amplitude":0.03,"u0":0.3,"v0":0.7,"sigma":0.08},
      {"type":"gaussian","amplitude":0.03,"u0":0.7,"v0":0.7,"sigma":0.08}]})");
  BakeOptions bo;
  bo.width = bo.height = 256;
  const Image map = bake_normal_map(*plane, domes, bo);
  World w;
  RenderObject sq;
  sq.surface = single_face(plane);
  sq.bump = std::make_shared<NormalMapDisplacement>(map, NormalMapConvention::opengl,
                                                    Wrap::clamp_to_edge, plane);
  sq.model = translate(Vec3(-1, -1, 0)) * scale(2.0);
  sq.material.albedo = Vec3(0.75, 0.75, 0.78);
  sq.resolution = 1;
  w.objects.push_back(sq);
  const Mat4 view = translate(Vec3(0, 0, -2.7)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.ambient = 0.15;
  const Vec3 left = Vec3(-1, 0, 0.6).normalized(), right = Vec3(1, 0, 0.6).normalized();
  w.lights = {{left, Vec3(1, 1, 1), true}};
  const Image from_left = render(w, view, proj, s);
  w.lights = {{right, Vec3(1, 1, 1), true}};
  const Image from_right = render(w, view, proj, s);
  // Each dome's left half against its right half, in pixels: the dome at (u0, v0) of the square
  // spanning ±1 lies at pixel ((2 u0 − 1) / (2.7 tan 20°) + 1) · size/2.
  const double k = a.size / 2.0 / (2.7 * std::tan(20 * kPi / 180));
  double left_lit = 0, right_lit = 0;
  for (double u0 : {0.3, 0.7})
    for (double v0 : {0.3, 0.7}) {
      const double cx = a.size / 2.0 + (2 * u0 - 1) * k, cy = a.size / 2.0 + (2 * v0 - 1) * k,
                   r = 0.16 * k;
      const auto half = [&](const Image& img, int sign) {
        return mean_brightness(img, [&](int x, int y) {
          const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
          return dx * dx + dy * dy < r * r && dx * sign > 0;
        });
      };
      left_lit += half(from_left, -1) - half(from_left, +1);
      right_lit += half(from_right, -1) - half(from_right, +1);
    }
  Checks check;
  check(max_abs_difference(from_left, from_right) > 0.1, "the two lightings differ");
  check(left_lit > 0.05, "lit from the left, the domes' left flanks are brighter (" +
                             fmt("%+.3f", left_lit / 4) + ")");
  check(right_lit < -0.05,
        "lit from the right, the right flanks are (" + fmt("%+.3f", right_lit / 4) + ")");
  save(a, "03_normal_map_lighting", hstack({from_left, from_right}),
       "A normal map, lit from the left and from the right",
       "A flat square whose only relief is a 256 x 256 tangent-space normal map of four Gaussian "
       "domes (OpenGL "
       "convention). Mean brightness, left flank minus right flank, per dome.",
       {{"left light: left - right", fmt("%+.3f", left_lit / 4)},
        {"right light: left - right", fmt("%+.3f", right_lit / 4)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "03_normal_map_lighting: error: %s\n", e.what());
  return 1;
}
