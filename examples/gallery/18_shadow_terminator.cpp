// 18 — Shadows and the bump terminator. A bumped ball over a floor, lit from the side by a
// point light with a cube shadow map (PCF, slope-scaled bias). Left: the bump shaded as is —
// past the ball's geometric terminator, where no light can reach the surface, the bumped
// normals still turn towards the light and catch it, until the shadow map cuts them off.
// Right: with the shadowing term of Conty Estevez et al. 2019 (Material::bump_terminator),
// which fades each light out where the unbumped surface turns away from it. The numbers count
// the pixels beyond the geometric terminator that the plain bump lights.
#include <cmath>

#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  RenderObject floor;
  floor.surface = make_surface_set(R"({"type":"plane"})");
  floor.model = translate(Vec3(-2.5, -2.5, 0)) * Eigen::Affine3d(Eigen::Scaling(5.0)).matrix();
  floor.resolution = 4;
  floor.material.albedo = Vec3(0.75, 0.75, 0.72);
  RenderObject ball;
  const Vec3 center(0, 0, 0.9);
  const double radius = 0.7;
  ball.surface = make_surface_set(R"({"type":"sphere","radius":0.7})");
  ball.model = translate(center);
  ball.resolution = 64;
  ball.bump = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":14,"fv":9})");
  ball.material.albedo = Vec3(0.85, 0.45, 0.2);
  ball.material.specular = 0.25;
  ball.material.shininess = 30;
  w.objects = {floor, ball};
  const Mat4 view = look_at(Vec3(0, -4.2, 2.4), Vec3(0, 0, 0.6), Vec3(0, 0, 1));
  const Mat4 proj = perspective(40, 1, 0.5, 20);
  const Vec3 light_world(3.2, -0.6, 1.4);
  Light l;
  l.position = (view * light_world.homogeneous()).head<3>();
  l.shadow = true;
  l.shadow_map_size = 1024;
  w.lights = {l};
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.08, 0.08, 0.1, 1);
  s.ambient = 0.08;
  const Image plain = render(w, view, proj, s);
  w.objects[1].material.bump_terminator = true;
  const Image fixed = render(w, view, proj, s);
  // The pixels whose ray meets the ball where its unbumped normal faces away from the light
  // (n_g . L < -0.05): the plain bump lights many of them; the term leaves the ambient.
  const Mat4 inv = view.inverse();
  const Vec3 eye = inv.block<3, 1>(0, 3);
  const double t = std::tan(20 * kPi / 180);
  int beyond = 0, lit_plain = 0, lit_fixed = 0;
  double brightest_plain = 0, brightest_fixed = 0;
  const double ambient_level = s.ambient * 0.85;  // the red channel's ambient, linear
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      const Vec3 d = (inv.block<3, 3>(0, 0) *
                      Vec3((2 * (x + 0.5) / a.size - 1) * t, (2 * (y + 0.5) / a.size - 1) * t, -1))
                         .normalized();
      const Vec3 oc = eye - center;
      const double b = oc.dot(d), c = oc.squaredNorm() - radius * radius;
      if (b * b - c < 0.02) continue;  // misses the ball, or grazes its outline
      const Vec3 hit = eye + (-b - std::sqrt(b * b - c)) * d;
      const Vec3 ng = (hit - center).normalized(), L = (light_world - hit).normalized();
      if (ng.dot(L) > -0.05) continue;
      ++beyond;
      // Stored sRGB, decoded: the linear light that reached the pixel beyond the ambient.
      const double p = gl_srgb_to_linear(plain.at(x, y, 0)) - ambient_level,
                   f = gl_srgb_to_linear(fixed.at(x, y, 0)) - ambient_level;
      lit_plain += p > 0.02, lit_fixed += f > 0.02;
      brightest_plain = std::max(brightest_plain, p);
      brightest_fixed = std::max(brightest_fixed, f);
    }
  Checks check;
  check(beyond > a.size * a.size / 50,
        std::to_string(beyond) + " ball pixels lie beyond the geometric terminator");
  check(lit_plain > beyond / 100, "the plain bump lights " + std::to_string(lit_plain) +
                                      " of them (up to " + fmt("%.2f", brightest_plain) +
                                      " in linear light)");
  check(lit_fixed == 0, "with the terminator term: " + std::to_string(lit_fixed) + " (up to " +
                            fmt("%.3f", brightest_fixed) + ")");
  save(a, "18_shadow_terminator", hstack({plain, fixed}),
       "Shadows and the bump terminator: plain bump, Conty Estevez et al. 2019",
       "A bumped ball over a floor, a point light with a 1024^2 cube shadow map (bilinear "
       "PCF, slope-scaled polygon offset), 4x MSAA, sRGB. Left: the bump as is: beyond the "
       "ball's geometric terminator the bumped normals catch the light (" +
           std::to_string(lit_plain) + " of " + std::to_string(beyond) +
           " pixels there lit, up to " + fmt("%.2f", brightest_plain) +
           " in linear light) until the shadow map cuts them off. Right: with the shadowing "
           "term G' = -G^3 + G^2 + G, G = min(1, n_g.L / ((n.L)(n_g.n))): " +
           std::to_string(lit_fixed) + " lit there.",
       {{"pixels beyond the terminator", std::to_string(beyond)},
        {"lit there, plain bump", std::to_string(lit_plain)},
        {"lit there, with the term", std::to_string(lit_fixed)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "18_shadow_terminator: error: %s\n", e.what());
  return 1;
}
