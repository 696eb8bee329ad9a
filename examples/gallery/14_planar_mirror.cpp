// 14 — A planar mirror by the two-pass method: the scene is first rendered reflected in the
// mirror's plane (view · R, with a user clip plane cutting away what lies behind the mirror),
// then that image is the mirror's texture, read back at each of the mirror's own pixels.
// Left: the mirror floor; right: the same floor matte, for comparison.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  RenderObject mirror = quad(translate(Vec3(-2, -2, 0)) * scale(4.0), Vec3(0.3, 0.3, 0.35));
  mirror.material.reflection = Reflection::planar_mirror;
  mirror.material.reflectivity = 0.85;
  w.objects.push_back(mirror);
  RenderObject ball;
  ball.surface = make_surface_set(R"({"type":"sphere","radius":0.5})");
  ball.bump = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":10,"fv":5})");
  ball.model = translate(Vec3(-0.4, 0.6, 0.7));
  ball.material.albedo = Vec3(0.9, 0.2, 0.15);
  ball.material.specular = 0.5;
  ball.resolution = 48;
  w.objects.push_back(ball);
  RenderObject ring;
  ring.surface = make_surface_set(R"({"type":"torus","major_radius":0.45,"minor_radius":0.15})");
  ring.model = translate(Vec3(0.7, 0.2, 0.35)) * rotate(0, 70);
  ring.material.albedo = Vec3(0.2, 0.5, 0.9);
  ring.material.specular = 0.4;
  ring.resolution = 48;
  w.objects.push_back(ring);
  const Vec3 eye(0, -3.2, 1.6);
  const Mat4 view = look_at(eye, Vec3(0, 0.3, 0.2), Vec3(0, 0, 1)),
             proj = perspective(45, 1, 0.1, 20);
  w.lights = {{(view * Vec4(2, -2, 4, 1)).head<3>(), Vec3(1, 1, 1), false}};
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.12, 0.12, 0.15, 1);
  s.target = RenderTarget::float32;
  RenderStats st;
  const Image img = render(w, view, proj, s, &st);
  w.objects[0].material.reflection = Reflection::none;
  const Image matte = render(w, view, proj, s);
  // Check: mirror pixels whose reflected ray hits the red ball are reddish; where it misses
  // everything, the mirror shows (1 − k)·floor + k·clear.
  int hit = 0, hit_red = 0, miss = 0, miss_ok = 0;
  const Vec3 c_ball(-0.4, 0.6, 0.7);
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      const Vec3 d = pixel_ray(view, proj, x, y, a.size, a.size);
      if (d.z() >= 0) continue;
      const Vec3 p = eye + (-eye.z() / d.z()) * d;
      if (std::abs(p.x()) > 1.9 || std::abs(p.y()) > 1.9) continue;
      const auto ray_hits = [&](const Vec3& o, const Vec3& dir, const Vec3& c, double r,
                                double margin) {
        const Vec3 oc = o - c;
        const double b = oc.dot(dir), q = oc.squaredNorm() - r * r;
        return b * b - q > margin && -b > 0;
      };
      if (ray_hits(eye, d, c_ball, 0.5, -0.05) ||
          ray_hits(eye, d, Vec3(0.7, 0.2, 0.35), 0.62, -0.05))
        continue;  // occluded
      const Vec3 r(d.x(), d.y(), -d.z());
      if (ray_hits(p, r, c_ball, 0.5, 0.03)) {
        ++hit;
        // Red dominates (the reflection sees the ball's underside: dark, but red).
        hit_red +=
            img.at(x, y, 0) > 1.5f * img.at(x, y, 2) && img.at(x, y, 0) > 1.5f * img.at(x, y, 1);
      } else if (!ray_hits(p, r, c_ball, 0.5, -0.03) &&
                 !ray_hits(p, r, Vec3(0.7, 0.2, 0.35), 0.62, -0.03)) {
        ++miss;
        miss_ok += std::abs(img.at(x, y, 2) - (0.15 * matte.at(x, y, 2) + 0.85 * 0.15)) < 0.02;
      }
    }
  Checks check;
  check(hit > 20 && hit_red > 0.95 * hit, "the ball's reflection: " + std::to_string(hit_red) +
                                              " of " + std::to_string(hit) + " traced pixels red");
  check(miss > 100 && miss_ok > 0.98 * miss,
        "elsewhere the mirror shows the background: " + std::to_string(miss_ok) + " of " +
            std::to_string(miss));
  save(a, "14_planar_mirror", hstack({img, matte}), "A planar mirror, two passes",
       "Pass 1 renders the scene reflected in the floor's plane (clipped at the plane); pass 2 "
       "reads that image back at "
       "the mirror's pixels, mixed 85 % with the floor's own shading. Right: the floor without the "
       "mirror.",
       {{"mirror pass ms", fmt("%.1f", st.passes_ms)},
        {"traced reflection pixels", std::to_string(hit)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "14_planar_mirror: error: %s\n", e.what());
  return 1;
}
