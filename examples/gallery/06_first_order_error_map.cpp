// 06 — Exact vs first-order: the angle between Blinn's first-order normal and the exact normal
// of p + d n, as a heat map painted on the torus (a texture at the face's (u, v)), with its color
// bar (bottom 0, top = the maximum), and the bound of bump/normals.hpp checked at every texel.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  const SurfaceSet torus =
      make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  const DisplacementPtr bump =
      make_displacement(R"({"type":"waves","amplitude":0.02,"fu":12,"fv":6})");
  // The error on a texel grid of (u, v).
  const int TW = 512, TH = 256;
  std::vector<double> u, v;
  for (int j = 0; j < TH; ++j)
    for (int i = 0; i < TW; ++i) u.push_back((i + 0.5) / TW), v.push_back((j + 0.5) / TH);
  std::vector<Vec3> exact(u.size()), first(u.size());
  displace_batch(torus, bump, {}, u, v, NormalMethod::exact, {}, exact);
  displace_batch(torus, bump, {}, u, v, NormalMethod::first_order, {}, first);
  double emax = 0, emin = 1e9;
  std::vector<double> err(u.size());
  for (std::size_t k = 0; k < u.size(); ++k)
    err[k] = angle_between(exact[k], first[k]), emax = std::max(emax, err[k]),
    emin = std::min(emin, err[k]);
  Image heat_tex(TW, TH, 3);
  for (int j = 0; j < TH; ++j)
    for (int i = 0; i < TW; ++i) {
      const Vec3 c = heat(err[static_cast<std::size_t>(j * TW + i)] / emax);
      for (int k = 0; k < 3; ++k) heat_tex.at(i, j, k) = static_cast<float>(c[k]);
    }
  World w;
  RenderObject ob;
  ob.surface = torus;
  ob.material.albedo = Vec3(1, 1, 1);
  ob.material.texture = std::make_shared<Texture>(heat_tex);
  ob.model = rotate(0, -55) * rotate(2, 20);
  ob.resolution = 64, ob.resolution_v = 32;
  w.objects.push_back(ob);
  const Mat4 view = translate(Vec3(0, 0, -4.3)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.ambient = 1;  // the color is the map: no lighting
  s.clear = Vec4(0.08, 0.08, 0.1, 1);
  const Image img = render(w, view, proj, s);
  const AccuracyReport rep = accuracy_study(torus, bump, 128);
  Checks check;
  check(std::abs(emax - rep.first_order_error.max) <= 0.05 * rep.first_order_error.max,
        "the map's maximum " + fmt("%.3e", emax) + " rad matches the accuracy study's " +
            fmt("%.3e", rep.first_order_error.max));
  check(emax > 10 * std::max(emin, 1e-300),
        "the error varies over the torus: min " + fmt("%.2e", emin) + ", max " + fmt("%.2e", emax));
  // The bound of bump/normals.hpp holds at every texel of the map.
  std::vector<double> bound(u.size());
  first_order_error_bound_batch(torus, bump, {}, u, v, bound);
  std::size_t violations = 0;
  for (std::size_t k = 0; k < u.size(); ++k) violations += bound[k] < err[k];
  check(violations == 0, "the error bound holds at all " + std::to_string(u.size()) + " texels");
  save(a, "06_first_order_error_map", hstack({img, color_bar(std::max(8, a.size / 16), a.size)}),
       "Exact vs first-order: the angular error",
       "Torus R = 1, r = 0.4 with waves a = 0.02 (12 x 6). Color: angle(first-order, exact) from 0 "
       "(bottom of the bar) "
       "to " +
           fmt("%.2e", emax) + " rad (top).",
       {{"max error (rad)", fmt("%.3e", emax)},
        {"study max (rad)", fmt("%.3e", rep.first_order_error.max)},
        {"max bound (rad)", fmt("%.3e", rep.error_bound.max)},
        {"slope first-order", fmt("%.3f", rep.slope)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "06_first_order_error_map: error: %s\n", e.what());
  return 1;
}
