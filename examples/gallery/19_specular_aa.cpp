// 19 — Specular aliasing of a bump, and three answers to it. A torus bumped by fine waves (80
// and 32 periods around, about two pixels a period at 384 px) under a point light, shininess
// 256. Left to right: the lobe at each pixel's own normal (sparkle and moiré); Toksvig's fix
// from the mean normal's length over the mip footprint; "footprint" (ours), the covariance of
// the bumped normal over the pixel's exact footprint from the bump's closed-form moments,
// widening the lobe as a Gaussian; the 16 x 16 supersampled reference. The numbers are RMSE
// against the reference over the pixels the torus covers fully.
#include <cmath>

#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  RenderObject torus;
  torus.surface = make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  torus.bump = make_displacement(R"({"type":"waves","amplitude":0.0045,"fu":80,"fv":32})");
  torus.model = rotate(0, -55) * rotate(2, 20);
  torus.resolution = 256, torus.resolution_v = 96;
  torus.material.albedo = Vec3(0.25, 0.25, 0.25);
  torus.material.specular = 0.5;
  torus.material.shininess = 256;
  w.objects = {torus};
  w.lights = {{Vec3(2, 3, 3), Vec3(1, 1, 1), false}};
  const Mat4 view = translate(Vec3(0, 0, -3.4)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.1, 0.1, 0.12, 0);
  const auto draw = [&](SpecularAA aa) {
    w.objects[0].material.specular_aa = aa;
    return render(w, view, proj, s);
  };
  const Image none = draw(SpecularAA::none), tok = draw(SpecularAA::toksvig),
              fp = draw(SpecularAA::footprint);
  s.samples = 1, s.supersample = 16;
  const Image ref = draw(SpecularAA::none);
  int covered = 0;
  const auto rmse = [&](const Image& img) {
    double se = 0;
    covered = 0;
    for (int y = 0; y < a.size; ++y)
      for (int x = 0; x < a.size; ++x) {
        if (ref.at(x, y, 3) < 1.0f) continue;  // silhouettes are MSAA's business
        ++covered;
        for (int c = 0; c < 3; ++c) se += std::pow(255.0 * (img.at(x, y, c) - ref.at(x, y, c)), 2);
      }
    return std::sqrt(se / std::max(1, 3 * covered));
  };
  const double en = rmse(none), et = rmse(tok), ef = rmse(fp);
  Checks check;
  check(covered > a.size * a.size / 8, std::to_string(covered) + " pixels inside the torus");
  check(ef <= 0.5 * en, "footprint within half the unfiltered error: RMSE " + fmt("%.2f", ef) +
                            " against " + fmt("%.2f", en) + " (8-bit steps, sRGB)");
  check(ef <= 0.8 * et, "and within 0.8 of Toksvig's: " + fmt("%.2f", et));
  // Half the frame, enlarged 2x (nearest neighbor): the sparkle is a pixel-scale pattern.
  const int z = a.size / 2, x0 = a.size / 4, y0 = a.size / 4;
  const auto zoom = [&](const Image& img) {
    Image out(2 * z, 2 * z, 4);
    for (int y = 0; y < 2 * z; ++y)
      for (int x = 0; x < 2 * z; ++x)
        for (int c = 0; c < 4; ++c)
          out.at(x, y, c) = c == 3 ? 1.0f : img.at(x0 + x / 2, y0 + y / 2, c);
    return out;
  };
  save(a, "19_specular_aa", hstack({zoom(none), zoom(tok), zoom(fp), zoom(ref)}),
       "Specular aliasing: none, Toksvig, footprint, 16 x 16 reference",
       "A torus bumped by fine waves (about two pixels a period), shininess 256, the center of "
       "the frame enlarged 2x; 4x MSAA into sRGB. Left to right: the lobe at each pixel's own "
       "normal (sparkle, moire); Toksvig from the mean normal's length over the mip footprint; "
       "footprint, the bumped normal's covariance over the pixel's exact footprint (the waves' "
       "closed-form moments) widening the lobe; the 16 x 16 supersampled reference. RMSE "
       "against the reference over the " +
           std::to_string(covered) + " pixels inside the torus: none " + fmt("%.2f", en) +
           ", toksvig " + fmt("%.2f", et) + ", footprint " + fmt("%.2f", ef) + " (8-bit steps).",
       {{"pixels", std::to_string(covered)},
        {"RMSE none", fmt("%.2f", en)},
        {"RMSE toksvig", fmt("%.2f", et)},
        {"RMSE footprint", fmt("%.2f", ef)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "19_specular_aa: error: %s\n", e.what());
  return 1;
}
