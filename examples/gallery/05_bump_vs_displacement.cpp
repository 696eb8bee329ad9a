// 05 — Bump mapping vs true displacement. Left: a coarse sphere (24 × 12 cells) bump-mapped with
// the exact normal of p + d n; middle: the same surface truly displaced (its vertices moved to
// p + d n on a 384 × 192 grid); right: their difference (×4). The normals are the same, so inside
// the disc bump mapping gets most of the shading right — what it misses is parallax (each pixel
// sees a slightly different (u, v)) and, above all, the silhouette, which only displacement changes.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  RenderObject ball;
  ball.surface = make_surface_set(R"({"type":"sphere","radius":1})");
  ball.bump = make_displacement(R"({"type":"waves","amplitude":0.05,"fu":12,"fv":6})");
  ball.material.albedo = Vec3(0.55, 0.7, 0.9);
  ball.material.specular = 0.3;
  ball.resolution = 24, ball.resolution_v = 12;
  w.objects.push_back(ball);
  w.lights = {{Vec3(3, 3, 4), Vec3(1, 1, 1), false}};
  const Mat4 view = translate(Vec3(0, 0, -3.6)) * rotate(0, -70),
             proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.08, 0.08, 0.1, 0);  // alpha 0 marks the background
  s.threads = 0;
  RenderStats sb, sd;
  Image bump, disp, smooth;
  w.objects[0].material.bump_method = NormalMethod::none;
  smooth = render(w, view, proj, s);
  w.objects[0].material.bump_method = NormalMethod::exact;
  const double ms_bump = time_ms([&] { bump = render(w, view, proj, s, &sb); });
  w.objects[0].displace = true;
  w.objects[0].resolution = 384, w.objects[0].resolution_v = 192;
  const double ms_disp = time_ms([&] { disp = render(w, view, proj, s, &sd); });
  // Where both cover a pixel (and its neighbors), compare shading; elsewhere count silhouette pixels.
  int both = 0, only_one = 0;
  double interior = 0, interior_smooth = 0;
  const auto covered = [](const Image& img, int x, int y) { return img.at(x, y, 3) > 0.5f; };
  for (int y = 1; y + 1 < a.size; ++y)
    for (int x = 1; x + 1 < a.size; ++x) {
      const bool cb = covered(bump, x, y), cd = covered(disp, x, y);
      only_one += cb != cd;
      bool deep = cb && cd;
      for (int dy = -1; dy <= 1 && deep; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          deep = deep && covered(bump, x + dx, y + dy) && covered(disp, x + dx, y + dy);
      if (!deep) continue;
      ++both;
      for (int k = 0; k < 3; ++k) {
        interior += std::abs(bump.at(x, y, k) - disp.at(x, y, k));
        interior_smooth += std::abs(smooth.at(x, y, k) - disp.at(x, y, k));
      }
    }
  interior /= 3.0 * std::max(both, 1);
  interior_smooth /= 3.0 * std::max(both, 1);
  Checks check;
  check(only_one > a.size / 4, "the displaced silhouette differs: " + std::to_string(only_one) +
                                   " pixels covered by one only");
  check(interior < 0.6 * interior_smooth,
        "inside, bump mapping is much closer to displacement than no bump: mean |difference| " +
            fmt("%.4f", interior) + " vs " + fmt("%.4f", interior_smooth));
  const long long tb = 2LL * 24 * 12, td = 2LL * 384 * 192;
  save(a, "05_bump_vs_displacement", hstack({bump, disp, difference(bump, disp, 4)}),
       "Bump mapping vs true displacement",
       "Left: " + std::to_string(tb) + " triangles, bump-mapped with exact per-pixel normals (" +
           fmt("%.0f", ms_bump) + " ms). Middle: " + std::to_string(td) +
           " triangles, vertices moved to p + d n (" + fmt("%.0f", ms_disp) +
           " ms). Right: |difference| x 4 - the silhouette.",
       {{"triangles bump / displaced", std::to_string(tb) + " / " + std::to_string(td)},
        {"ms bump / displaced", fmt("%.0f", ms_bump) + " / " + fmt("%.0f", ms_disp)},
        {"silhouette pixels", std::to_string(only_one)},
        {"interior mean |diff| bump / none",
         fmt("%.4f", interior) + " / " + fmt("%.4f", interior_smooth)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "05_bump_vs_displacement: error: %s\n", e.what());
  return 1;
}
