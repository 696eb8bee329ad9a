// 17 — MSAA at a silhouette. The benchmark's bumped torus, its hole's rim against the
// background; each panel shows the same part of the frame enlarged 4x (nearest
// neighbor): one sample per pixel (stair steps), 4x and 8x MSAA as GL defines them (coverage
// per sample, shading once per pixel), and the 16 x 16 supersampled reference. The numbers are
// RMSE against the reference over the pixels a silhouette crosses (where 1x and 4x differ).
#include <cmath>

#include "../gallery.hpp"

using namespace gallery;

namespace {

// The w x h corner at (x0, y0), enlarged k times by nearest neighbor.
Image zoom(const Image& img, int x0, int y0, int w, int h, int k) {
  Image out(w * k, h * k, 4);
  for (int y = 0; y < h * k; ++y)
    for (int x = 0; x < w * k; ++x)
      for (int c = 0; c < 4; ++c) out.at(x, y, c) = img.at(x0 + x / k, y0 + y / k, c);
  return out;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  RenderObject torus;
  torus.surface = make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  torus.bump = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":20,"fv":20})");
  torus.model = rotate(0, -60) * rotate(2, 30);
  torus.resolution = 200, torus.resolution_v = 80;
  torus.material.albedo = Vec3(0.8, 0.45, 0.25);
  torus.material.specular = 0.6;
  torus.material.shininess = 64;
  torus.material.bump_method = NormalMethod::first_order;
  w.objects = {torus};
  w.lights = {{Vec3(3, 4, 2), Vec3(1, 1, 1), false}};
  const Mat4 view = translate(Vec3(0.2, 0.1, -3.0)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.1, 0.1, 0.12, 1);
  s.samples = 1;
  const Image one = render(w, view, proj, s);
  s.samples = 4;
  const Image four = render(w, view, proj, s);
  s.samples = 8;
  const Image eight = render(w, view, proj, s);
  s.samples = 1, s.supersample = 16;
  const Image ref = render(w, view, proj, s);
  // RMSE (8-bit steps, RGB) against the reference over the silhouette pixels.
  std::vector<bool> edge(static_cast<std::size_t>(a.size * a.size));
  int edges = 0;
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      bool d = false;
      for (int c = 0; c < 3; ++c) d = d || one.at(x, y, c) != four.at(x, y, c);
      edge[static_cast<std::size_t>(y * a.size + x)] = d;
      edges += d;
    }
  const auto rmse = [&](const Image& img) {
    double se = 0;
    for (int y = 0; y < a.size; ++y)
      for (int x = 0; x < a.size; ++x)
        if (edge[static_cast<std::size_t>(y * a.size + x)])
          for (int c = 0; c < 3; ++c)
            se += std::pow(255.0 * (img.at(x, y, c) - ref.at(x, y, c)), 2);
    return std::sqrt(se / std::max(1, 3 * edges));
  };
  const double e1 = rmse(one), e4 = rmse(four), e8 = rmse(eight);
  Checks check;
  check(edges > a.size, std::to_string(edges) + " pixels on a silhouette");
  // 4x fixes coverage, not the shading's own aliasing inside those pixels (one shade per
  // pixel): measured 0.44 of the 1x error at 384 px, 0.56 at the suite's 96 px.
  check(e4 < 0.65 * e1, "4x MSAA is nearer the reference there: RMSE " + fmt("%.1f", e4) +
                            " against " + fmt("%.1f", e1) + " at 1x (8-bit steps)");
  check(e8 < e4, "8x nearer still: " + fmt("%.1f", e8));
  const int z = a.size / 4;  // a quarter of the frame enlarged: the hole's rim
  const int x0 = a.size * 2 / 5, y0 = a.size * 2 / 5;
  save(a, "17_msaa_silhouette",
       hstack({zoom(one, x0, y0, z, z, 4), zoom(four, x0, y0, z, z, 4),
               zoom(eight, x0, y0, z, z, 4), zoom(ref, x0, y0, z, z, 4)}),
       "MSAA at a silhouette: 1x, 4x, 8x, 16 x 16 reference",
       "The bumped torus's inner rim against the background, a quarter of the frame enlarged 4x. "
       "Left to right: one sample "
       "per pixel; 4x and 8x MSAA as GL defines them (coverage, depth and blending per sample, "
       "shading once per pixel at its center, box resolve in linear on the sRGB target); the 16 x "
       "16 supersampled reference. RMSE against the reference over the " +
           std::to_string(edges) + " silhouette pixels: 1x " + fmt("%.1f", e1) + ", 4x " +
           fmt("%.1f", e4) + ", 8x " + fmt("%.1f", e8) + " (8-bit steps).",
       {{"silhouette pixels", std::to_string(edges)},
        {"RMSE 1x", fmt("%.2f", e1)},
        {"RMSE 4x", fmt("%.2f", e4)},
        {"RMSE 8x", fmt("%.2f", e8)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "17_msaa_silhouette: error: %s\n", e.what());
  return 1;
}
