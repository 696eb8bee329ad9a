// 11 — Image blending: n images, each weighted 1/n — the accumulation trick of fixed-function
// GL (glBlendColor(…, 1/n), glBlendFunc(CONSTANT_ALPHA, ONE)) used here for motion blur: five
// renders of a spinning torus averaged. Left: one frame; middle: the 8-bit GL average (1/5 is
// exactly 51/255); right: its difference to the exact float mean (×32), the 8-bit rounding.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  RenderObject torus;
  torus.surface = make_surface_set(R"({"type":"torus","major_radius":0.9,"minor_radius":0.35})");
  torus.bump = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":16,"fv":6})");
  torus.material.albedo = Vec3(0.9, 0.6, 0.2);
  torus.material.specular = 0.4;
  torus.resolution = 64, torus.resolution_v = 24;
  w.lights = {{Vec3(2, 3, 3), Vec3(1, 1, 1), false}};
  const Mat4 view = translate(Vec3(0, 0, -3.5)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.08, 0.08, 0.1, 1);
  const int n = 5;
  std::vector<Image> frames;
  for (int k = 0; k < n; ++k) {
    torus.model = rotate(0, -50) * rotate(2, 6.0 * k);
    w.objects = {torus};
    frames.push_back(render(w, view, proj, s));
  }
  Image gl8(a.size, a.size, 4), exact(a.size, a.size, 4);
  int worst_steps = 0;
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      std::vector<Rgba8> px8(n);
      std::vector<Eigen::Vector4d> px(n);
      for (int k = 0; k < n; ++k) {
        px[static_cast<std::size_t>(k)] = frames[static_cast<std::size_t>(k)].texel(x, y);
        for (int c = 0; c < 4; ++c)
          px8[static_cast<std::size_t>(k)][static_cast<std::size_t>(c)] =
              static_cast<std::uint8_t>(std::lround(px[static_cast<std::size_t>(k)][c] * 255));
      }
      const Rgba8 b = blend_average8(px8);
      const Eigen::Vector4d m = blend_average(px);
      for (int c = 0; c < 4; ++c) {
        gl8.at(x, y, c) = static_cast<float>(b[static_cast<std::size_t>(c)] / 255.0);
        exact.at(x, y, c) = static_cast<float>(m[c]);
        worst_steps = std::max(
            worst_steps,
            static_cast<int>(std::lround(std::abs(b[static_cast<std::size_t>(c)] - m[c] * 255))));
      }
    }
  Checks check;
  check(worst_steps <= (n + 1) / 2, "the 8-bit average is within " + std::to_string(worst_steps) +
                                        " steps of the exact mean (bound: n/2 rounded up)");
  check(max_abs_difference(gl8, frames[0]) > 0.1, "the blur differs from a single frame");
  save(a, "11_image_blending", hstack({frames[0], gl8, difference(gl8, exact, 32)}),
       "Image blending: n images, each 1/n",
       "Five frames of a spinning torus (6 degrees apart) blended with CONSTANT_ALPHA, ONE and "
       "constant alpha 1/5 = 51/255, "
       "in GL's 8-bit arithmetic. Right: |GL 8-bit - exact mean| x 32.",
       {{"n", std::to_string(n)}, {"worst 8-bit error (steps)", std::to_string(worst_steps)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "11_image_blending: error: %s\n", e.what());
  return 1;
}
