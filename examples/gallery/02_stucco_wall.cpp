// 02 — Stucco wall: a plane with a noise bump under a grazing light (left) and a head-on light
// (right). Grazing light makes the relief visible; head-on light hides it — n·L barely changes
// when L is parallel to the unbumped normal.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  RenderObject wall;
  wall.surface = make_surface_set(R"({"type":"plane"})");
  wall.model = translate(Vec3(-1, -1, 0)) * scale(2.0);
  wall.bump = make_displacement(
      R"({"type":"noise","amplitude":0.006,"frequency":24,"octaves":4,"seed":11})");
  wall.material.albedo = Vec3(0.85, 0.8, 0.7);
  wall.resolution = 4;  // a coarse mesh: the shading is per pixel, exact
  w.objects.push_back(wall);
  const Mat4 view = translate(Vec3(0, 0, -2.6)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.ambient = 0.05;
  w.lights = {{Vec3(1, 0.25, 0.28).normalized(), Vec3(1, 1, 1), true}};  // 15° above the wall
  const Image grazing = render(w, view, proj, s);
  w.lights = {{Vec3(0, 0, 1), Vec3(1, 1, 1), true}};
  const Image head_on = render(w, view, proj, s);
  const auto contrast = [&](const Image& img) {
    double m = mean_brightness(img), v = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) v += std::pow(img.at(x, y, 0) - m, 2);
    return std::sqrt(v / (img.width() * img.height())) / std::max(m, 1e-9);
  };
  const double cg = contrast(grazing), ch = contrast(head_on);
  Checks check;
  check(cg > 3 * ch, "grazing light shows the relief: relative contrast " + fmt("%.3f", cg) +
                         " vs " + fmt("%.3f", ch) + " head-on");
  save(a, "02_stucco_wall", hstack({grazing, head_on}), "Stucco wall",
       "A plane bumped by 4-octave noise (a = 0.006), a 4 x 4 mesh shaded per pixel. Left: a "
       "directional light 15 degrees "
       "above the wall; right: head-on. Relative contrast (std/mean) is the figure.",
       {{"contrast grazing", fmt("%.3f", cg)}, {"contrast head-on", fmt("%.3f", ch)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "02_stucco_wall: error: %s\n", e.what());
  return 1;
}
