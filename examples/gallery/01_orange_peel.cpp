// 01 — Orange peel: a sphere bumped by solid (3-D) fractal noise, d = a·fbm(p), shaded per pixel
// with the *exact* normal of the displaced surface (a solid bump has no seams and no pinching at
// the poles, unlike a noise in (u, v)). Left: the smooth sphere; right: the same geometry with the bump.
// The peel is all normals: the silhouette stays a perfect circle (bump mapping moves no vertex).
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  RenderObject ball;
  ball.surface = make_surface_set(R"({"type":"sphere","radius":1})");
  ball.resolution = 48;
  ball.material.albedo = Vec3(0.95, 0.45, 0.08);
  ball.material.specular = 0.35;
  ball.material.shininess = 40;
  w.objects.push_back(ball);
  w.lights = {{Vec3(3, 4, 3), Vec3(1, 1, 1), false}};
  const Mat4 view = translate(Vec3(0, 0, -3.4)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.08, 0.08, 0.1, 1);
  const Image smooth = render(w, view, proj, s);
  w.objects[0].bump = make_displacement(
      R"({"type":"solid","amplitude":0.006,"field":{"type":"fbm","frequency":14,"octaves":3,"seed":3}})");
  RenderStats st;
  const Image peel = render(w, view, proj, s, &st);
  // Checks: the bump changes the shading inside the disc, not the silhouette.
  Checks check;
  int inside = 0, silhouette_changes = 0;
  double sq = 0;
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      const bool covered_a = smooth.at(x, y, 0) > 0.09f, covered_b = peel.at(x, y, 0) > 0.09f;
      silhouette_changes += covered_a != covered_b;
      if (!covered_a) continue;
      ++inside;
      sq += std::pow(peel.at(x, y, 0) - smooth.at(x, y, 0), 2);
    }
  const double rms = std::sqrt(sq / std::max(inside, 1));
  check(rms > 0.02,
        "the bump changes the shading inside the disc: rms " + fmt("%.3f", rms) + " of full scale");
  check(silhouette_changes <= a.size / 16, "the silhouette is the same circle (" +
                                               std::to_string(silhouette_changes) +
                                               " pixels differ)");
  save(a, "01_orange_peel", hstack({smooth, peel}), "Orange peel",
       "A sphere bumped by 3-octave solid fractal noise (a = 0.006, 14 cycles per unit), shaded "
       "per pixel with the exact "
       "normal of p + d n. Left without, right with the bump: the silhouette does not change.",
       {{"rms shading change", fmt("%.3f", rms)},
        {"fragments shaded", std::to_string(st.fragments_shaded)},
        {"render ms", fmt("%.1f", st.tessellate_ms + st.geometry_ms + st.raster_shade_ms)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "01_orange_peel: error: %s\n", e.what());
  return 1;
}
