// 08 — One reflective object, three environment maps of the same sky: a sphere map (GL_SPHERE_MAP,
// made for this view: it holds the whole sphere of directions in one disc, the directions behind
// the object squeezed into its rim), a cube map (the sky captured six times at 90°), and the
// lat-long map itself (whose poles are singular: the checkered ground pinches to a point below).
// Below each render, the map as stored.
#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  const Image sky = sky_lat_long(512, 256);
  const EnvironmentPtr lat_long = std::make_shared<LatLongMap>(sky);
  const Vec3 eye(0, -3.2, 0.9);
  const Mat4 view = look_at(eye, Vec3(0, 0, 0), Vec3(0, 0, 1)), proj = perspective(40, 1, 0.5, 20);
  // The cube map: the sky alone, captured from the origin.
  World sky_only;
  sky_only.environment = lat_long;
  RenderSettings cs = display_settings();
  cs.threads = 0;
  const auto cube =
      std::make_shared<CubeMap>(capture_cube_map(sky_only, view, Vec3::Zero(), 128, cs));
  // The sphere map for this view: texel (s, t) ↦ the eye-space normal n of the mirror ball in the
  // map, r = 2 n_z n − (0, 0, 1), looked up in the sky in world space.
  const int SM = 256;
  Image sphere_img(SM, SM, 4);
  const Eigen::Matrix3d eye_to_world = view.block<3, 3>(0, 0).inverse();
  for (int j = 0; j < SM; ++j)
    for (int i = 0; i < SM; ++i) {
      const double x = 2 * (i + 0.5) / SM - 1, y = 2 * (j + 0.5) / SM - 1, rr = x * x + y * y;
      Eigen::Vector4d c(0, 0, 0, 1);
      if (rr < 1) {
        const Vec3 n(x, y, std::sqrt(1 - rr));
        EnvironmentQuery q;
        q.world_direction = eye_to_world * (2 * n.z() * n - Vec3(0, 0, 1));
        c = lat_long->lookup(q);
      }
      for (int k = 0; k < 4; ++k) sphere_img.at(i, j, k) = static_cast<float>(c[k]);
    }
  const EnvironmentPtr sphere_map = std::make_shared<SphereMap>(sphere_img);
  RenderObject ob;
  ob.surface = make_surface_set(R"({"type":"torus","major_radius":0.8,"minor_radius":0.35})");
  ob.resolution = 64, ob.resolution_v = 32;
  ob.model = rotate(0, 25);
  ob.material.reflection = Reflection::environment;
  ob.material.reflectivity = 0.9;
  ob.material.albedo = Vec3(0.3, 0.3, 0.3);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.background_environment = true;
  s.target = RenderTarget::float32;
  std::vector<Image> renders;
  for (const EnvironmentPtr& env : {sphere_map, EnvironmentPtr(cube), lat_long}) {
    World w;
    w.environment = lat_long;  // the background is the same sky for all three
    ob.material.environment = env;
    w.objects = {ob};
    w.lights = {{Vec3(2, 3, 2), Vec3(0.6, 0.6, 0.6), false}};
    renders.push_back(render(w, view, proj, s));
  }
  // Agreement: over the object's pixels, cube vs lat-long (both exact up to filtering) and sphere
  // map vs lat-long (exact except where the rim squeezes directions behind the object).
  double cube_ll = 0, sphere_ll = 0;
  int n = 0;
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      bool differs_from_sky = false;
      const Vec3 d = pixel_ray(view, proj, x, y, a.size, a.size);
      EnvironmentQuery q;
      q.world_direction = d;
      const Eigen::Vector4d bg = lat_long->lookup(q);
      for (int k = 0; k < 3; ++k)
        differs_from_sky |= std::abs(renders[2].at(x, y, k) - bg[k]) > 1e-3;
      if (!differs_from_sky) continue;
      ++n;
      for (int k = 0; k < 3; ++k) {
        cube_ll += std::abs(renders[1].at(x, y, k) - renders[2].at(x, y, k));
        sphere_ll += std::abs(renders[0].at(x, y, k) - renders[2].at(x, y, k));
      }
    }
  cube_ll /= 3.0 * std::max(n, 1), sphere_ll /= 3.0 * std::max(n, 1);
  Checks check;
  check(n > a.size * a.size / 10, "the object covers " + std::to_string(n) + " pixels");
  check(cube_ll < 0.02,
        "cube map = lat-long up to filtering: mean |difference| " + fmt("%.4f", cube_ll));
  check(sphere_ll < 0.05, "sphere map = lat-long up to its rim's squeeze: mean |difference| " +
                              fmt("%.4f", sphere_ll));
  // The maps as stored, at panel width.
  const auto fit = [&](const Image& m) {
    Image out(a.size, a.size / 2, 4);
    for (int y = 0; y < out.height(); ++y)
      for (int x = 0; x < out.width(); ++x) {
        const int sx = x * m.width() / out.width(), sy = y * m.height() / out.height();
        for (int k = 0; k < 4; ++k) out.at(x, y, k) = k < m.channels() ? m.at(sx, sy, k) : 1.0f;
      }
    return out;
  };
  Image sm_panel =
      fit(sphere_img);  // a square squeezed to 2:1 would mislead: show it square, centerd
  sm_panel = Image(a.size, a.size / 2, 4);
  for (int y = 0; y < a.size / 2; ++y)
    for (int x = 0; x < a.size / 2; ++x)
      for (int k = 0; k < 4; ++k)
        sm_panel.at(x + a.size / 4, y, k) =
            sphere_img.at(x * SM / (a.size / 2), y * SM / (a.size / 2), k);
  const Image cross = cube->unfolded();
  Image cube_panel(a.size, a.size / 2, 4);
  for (int y = 0; y < a.size / 2; ++y)
    for (int x = 0; x < a.size * 2 / 3; ++x)
      for (int k = 0; k < 4; ++k)
        cube_panel.at(x + a.size / 6, y, k) =
            cross.at(x * cross.width() / (a.size * 2 / 3), y * cross.height() / (a.size / 2), k);
  const auto column = [](const Image& top, const Image& bottom) {
    Image c(top.width(), top.height() + bottom.height() + 4, 4);
    for (int y = 0; y < c.height(); ++y)
      for (int x = 0; x < c.width(); ++x)
        c.at(x, y, 0) = c.at(x, y, 1) = 0.05f, c.at(x, y, 2) = 0.06f, c.at(x, y, 3) = 1;
    for (int y = 0; y < bottom.height(); ++y)
      for (int x = 0; x < bottom.width(); ++x)
        for (int k = 0; k < 4; ++k) c.at(x, y, k) = bottom.at(x, y, k);
    for (int y = 0; y < top.height(); ++y)
      for (int x = 0; x < top.width(); ++x)
        for (int k = 0; k < 4; ++k) c.at(x, y + bottom.height() + 4, k) = top.at(x, y, k);
    return c;
  };
  save(
      a, "08_three_environment_maps",
      hstack({column(renders[0], sm_panel), column(renders[1], cube_panel),
              column(renders[2], fit(sky))}),
      "Sphere map, cube map, lat-long map",
      "The same reflective torus with the same sky stored three ways (below each render, the map). "
      "Mean |difference| "
      "to the lat-long render over the object: cube map " +
          fmt("%.4f", cube_ll) + ", sphere map " + fmt("%.4f", sphere_ll) +
          " (the sphere map is valid for this view only).",
      {{"cube vs lat-long", fmt("%.4f", cube_ll)}, {"sphere vs lat-long", fmt("%.4f", sphere_ll)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "08_three_environment_maps: error: %s\n", e.what());
  return 1;
}
