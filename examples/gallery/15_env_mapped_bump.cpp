// 15 — Environment-mapped bump mapping: a reflective torus with a waves bump in a lat-long sky.
// The reflection vector r = 2 (n'·v) n' − v uses the *bumped* normal n', so the bump ripples the
// reflected world. Left: no bump; middle: exact bumped normals; right: first-order (Blinn)
// normals — at this amplitude indistinguishable (their difference is reported).
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  w.environment = std::make_shared<LatLongMap>(sky_lat_long(1024, 512));
  RenderObject torus;
  torus.surface = make_surface_set(R"({"type":"torus","major_radius":0.9,"minor_radius":0.38})");
  torus.bump = make_displacement(R"({"type":"waves","amplitude":0.006,"fu":24,"fv":10})");
  torus.model = rotate(0, 20);
  torus.resolution = 64, torus.resolution_v = 32;
  torus.material.albedo = Vec3(0.2, 0.2, 0.2);
  torus.material.reflection = Reflection::environment;
  torus.material.reflectivity = 0.92;
  w.objects.push_back(torus);
  w.lights = {{Vec3(2, 3, 2), Vec3(0.5, 0.5, 0.5), false}};
  const Mat4 view = look_at(Vec3(0, -3.3, 1.1), Vec3(0, 0, 0), Vec3(0, 0, 1)),
             proj = perspective(40, 1, 0.5, 20);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.background_environment = true;
  s.target = RenderTarget::float32;
  std::vector<Image> panels;
  for (NormalMethod m : {NormalMethod::none, NormalMethod::exact, NormalMethod::first_order}) {
    w.objects[0].material.bump_method = m;
    panels.push_back(render(w, view, proj, s));
  }
  double bump_effect = 0, method_gap = 0;
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x)
      for (int k = 0; k < 3; ++k) {
        bump_effect += std::abs(panels[1].at(x, y, k) - panels[0].at(x, y, k));
        method_gap += std::abs(panels[1].at(x, y, k) - panels[2].at(x, y, k));
      }
  const double px = 3.0 * a.size * a.size;
  Checks check;
  check(bump_effect / px > 0.005,
        "the bump ripples the reflection: mean |bumped - smooth| " + fmt("%.4f", bump_effect / px));
  check(method_gap < 0.1 * bump_effect, "exact vs first-order differ " +
                                            fmt("%.1f", bump_effect / std::max(method_gap, 1e-30)) +
                                            "x less than bumped vs smooth");
  save(a, "15_env_mapped_bump", hstack(panels), "Environment-mapped bump mapping",
       "A reflective torus in a generated lat-long sky; r = 2 (n'.v) n' - v with the bumped "
       "normal. Left: smooth; middle: "
       "exact bump normals; right: first-order. Mean |difference| over the image: bumped vs "
       "smooth " +
           fmt("%.4f", bump_effect / px) + ", exact vs first-order " +
           fmt("%.5f", method_gap / px) + ".",
       {{"bumped vs smooth", fmt("%.4f", bump_effect / px)},
        {"exact vs first-order", fmt("%.5f", method_gap / px)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "15_env_mapped_bump: error: %s\n", e.what());
  return 1;
}
