// 12 — An object "sculpted from a block" of marble. The color is a solid texture — a function
// of the point p in space, marble(p) = a sine of x perturbed by turbulence — so the object looks
// carved from one block: no seams, no stretching at the poles, whatever its parametrization.
// The same field, as a solid bump d = a·T(p), roughens the surface. Left: sphere; right: torus.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  SolidParams mp;
  mp.kind = SolidKind::marble;
  mp.noise.frequency = 2.5, mp.noise.octaves = 5;
  mp.stripes = 6, mp.turbulence = 2.2;
  const SolidFieldPtr marble = make_solid_field(mp);
  const DisplacementPtr grain = make_displacement(
      R"({"type":"solid","amplitude":0.003,"field":{"type":"fbm","frequency":18,"octaves":3}})");
  const Mat4 view = translate(Vec3(0, 0, -3.3)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.07, 0.07, 0.08, 1);
  std::vector<Image> panels;
  for (const char* spec : {R"({"type":"sphere","radius":1})",
                           R"({"type":"torus","major_radius":0.85,"minor_radius":0.38})"}) {
    World w;
    RenderObject ob;
    ob.surface = make_surface_set(spec);
    ob.bump = grain;
    ob.model = rotate(0, -60);
    ob.resolution = 48;
    ob.material.albedo = Vec3(1, 1, 1);
    ob.material.solid = marble;
    ob.material.solid_colors[0] = Vec3(0.93, 0.92, 0.88),
    ob.material.solid_colors[1] = Vec3(0.28, 0.3, 0.36);
    ob.material.specular = 0.5, ob.material.shininess = 60;
    w.objects = {ob};
    w.lights = {{Vec3(2, 3, 3), Vec3(0.9, 0.9, 0.9), false}};
    panels.push_back(render(w, view, proj, s));
  }
  // Check: unlit and unbumped, a pixel's color is exactly the field's color at the point its ray
  // hits — the texture belongs to the block, not to the surface. (On a flat face, where the
  // tessellation is exact, so that the ray's hit point is the shaded point.)
  World w;
  RenderObject ob = quad(rotate(0, -50) * translate(Vec3(-1, -1, 0)) * scale(2.0), Vec3(1, 1, 1));
  ob.material.solid = marble;
  w.objects = {ob};
  RenderSettings flat = s;
  flat.ambient = 1;
  flat.cull_back = false;
  flat.target = RenderTarget::float32;
  const Image img = render(w, view, proj, flat);
  const Vec3 eye(0, 0, 3.3);
  const Mat4 inv_model = ob.model.inverse();
  double worst = 0, spread = 0;
  int n = 0;
  for (int y = 0; y < a.size; y += 3)
    for (int x = 0; x < a.size; x += 3) {
      const Vec3 d = pixel_ray(view, proj, x, y, a.size, a.size);
      // The plane z_model = 0: intersect in model coordinates.
      const Vec3 o = (inv_model * eye.homogeneous()).head<3>(),
                 dm = inv_model.block<3, 3>(0, 0) * d;
      const Vec3 pm = o + (-o.z() / dm.z()) * dm;
      if (pm.x() < 0.02 || pm.x() > 0.98 || pm.y() < 0.02 || pm.y() > 0.98) continue;
      const Vec3 expect =
          solid_color(*marble, pm, ob.material.solid_colors[0], ob.material.solid_colors[1]);
      const Vec3 got(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2));
      worst = std::max(worst, (got - expect).cwiseAbs().maxCoeff());
      spread = std::max(spread, (expect - ob.material.solid_colors[1]).norm());
      ++n;
    }
  Checks check;
  check(n > 50, std::to_string(n) + " pixels traced");
  check(worst < 1e-5, "each pixel shows marble(p) at its ray's hit point: max |difference| " +
                          fmt("%.1e", worst));
  check(spread > 0.3, "the marble is not uniform");
  save(a, "12_marble", hstack(panels), "Sculpted from a block: solid-texture marble",
       "Albedo marble(p) (a sine of x with 5-octave turbulence) and a solid fbm bump d = 0.003 "
       "fbm(18 p), on a sphere and "
       "a torus: the veins run through space, not along (u, v).",
       {{"ray-traced pixels checked", std::to_string(n)},
        {"max |color - marble(p)|", fmt("%.1e", worst)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "12_marble: error: %s\n", e.what());
  return 1;
}
