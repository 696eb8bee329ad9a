// 13 — A subdivision surface: the control cage (here a cube, drawn as its flat faces), its
// Catmull–Clark limit surface (OpenSubdiv, evaluated exactly per pixel), the limit bumped by a
// solid texture (a field of the point, so continuous across faces), and — on purpose — bumped
// by waves in each face's own (u, v), which meet at the face edges with different slopes: the
// ptex crease. Normals exact, from the limit's own derivatives.
#include <algorithm>
#include <cmath>

#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  const std::string mesh =
      "../tests/data/cube.obj";  // run from examples/ (the suite and scripts/demo do)
  const SurfaceSet limit = make_surface_set(R"({"type":"subdivision","mesh":")" + mesh + R"("})");
  const Mat4 model = rotate(0, -30) * rotate(2, 35);
  const Mat4 view = translate(Vec3(0, 0, -5.2)), proj = perspective(40, 1, 0.5, 20);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.07, 0.07, 0.08, 0);
  const std::vector<Light> lights = {{Vec3(3, 4, 4), Vec3(1, 1, 1), false}};
  // The cage: each control quad as a flat bilinear patch (a plane face over [0, 1]²).
  const ControlMesh cage = read_control_mesh(mesh);
  World wc;
  wc.lights = lights;
  std::size_t corner = 0;
  for (int fi = 0; fi < cage.face_count(); ++fi) {
    const std::size_t n = static_cast<std::size_t>(cage.face_sizes[static_cast<std::size_t>(fi)]);
    const auto P = [&](std::size_t k) {
      return cage.positions[static_cast<std::size_t>(cage.face_vertices[corner + k])];
    };
    const Vec3 p0 = P(0), p1 = P(1), p3 = P(n - 1);
    corner += n;
    Mat4 m = Mat4::
        Identity();  // (u, v, 0) ↦ p0 + u (p1 − p0) + v (p3 − p0): exact for the cube's planar quads
    m.block<3, 1>(0, 0) = p1 - p0, m.block<3, 1>(0, 1) = p3 - p0,
                     m.block<3, 1>(0, 2) = (p1 - p0).cross(p3 - p0).normalized();
    m.block<3, 1>(0, 3) = p0;
    RenderObject q = quad(model * m, Vec3(0.6, 0.62, 0.7));
    wc.objects.push_back(q);
  }
  RenderSettings cs = s;
  cs.cull_back = false;
  const Image cage_img = render(wc, view, proj, cs);
  World wl;
  wl.lights = lights;
  RenderObject lo;
  lo.surface = limit;
  lo.model = model;
  lo.resolution = 12;
  lo.material.albedo = Vec3(0.75, 0.55, 0.35);
  lo.material.specular = 0.3;
  wl.objects = {lo};
  const Image limit_img = render(wl, view, proj, s);
  const DisplacementPtr waves =
      make_displacement(R"({"type":"waves","amplitude":0.012,"fu":6,"fv":6})");
  const DisplacementPtr solid = make_displacement(
      R"({"type":"solid","amplitude":0.02,"field":{"type":"fbm","frequency":3,"octaves":3}})");
  wl.objects[0].bump = solid;
  const Image solid_img = render(wl, view, proj, s);
  wl.objects[0].bump = waves;
  const Image bumped = render(wl, view, proj, s);
  // The normal's jump across the face edges: every face's four edges sampled at 65 points
  // (shared edges share their parametrization, so each point meets its twin on the neighbor),
  // the exact bumped normal on both sides compared.
  const auto edge_jump = [&](const DisplacementPtr& bump) {
    std::vector<int> faces;
    std::vector<double> us, vs;
    const int m = 64;
    for (int f = 0; f < limit.face_count(); ++f)
      for (int e = 0; e < 4; ++e)
        for (int k = 0; k <= m; ++k) {
          const double t = static_cast<double>(k) / m;
          faces.push_back(f);
          us.push_back(e == 0 ? t : e == 1 ? 1.0 : e == 2 ? 1 - t : 0.0);
          vs.push_back(e == 0 ? 0.0 : e == 1 ? t : e == 2 ? 1.0 : 1 - t);
        }
    std::vector<Vec3> p(faces.size()), n(faces.size());
    displace_batch(limit, bump, faces, us, vs, NormalMethod::exact, p, n, PointMode::surface);
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      std::size_t twin = i;
      double best = 1e300;
      for (std::size_t j = 0; j < p.size(); ++j)
        if (faces[j] != faces[i] && (p[j] - p[i]).squaredNorm() < best)
          best = (p[j] - p[i]).squaredNorm(), twin = j;
      if (best > 1e-18) continue;  // no twin at this point (cannot happen on a closed cube)
      worst = std::max(worst, std::acos(std::clamp(n[i].dot(n[twin]), -1.0, 1.0)));
    }
    return worst * 180 / kPi;
  };
  const double jump_limit = edge_jump(make_displacement(R"({"type":"constant","value":0})")),
               jump_solid = edge_jump(solid), jump_waves = edge_jump(waves);
  // Checks: the limit surface lies inside the cage's hull (a Catmull–Clark property), so its image
  // is inside the cage's; the bump changes the shading.
  int limit_px = 0, outside = 0;
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      if (limit_img.at(x, y, 3) < 0.5f) continue;
      ++limit_px;
      outside += cage_img.at(x, y, 3) < 0.5f;
    }
  Checks check;
  check(limit_px > a.size * a.size / 10,
        "the limit surface covers " + std::to_string(limit_px) + " pixels");
  check(outside == 0, "and none outside the cage's image (" + std::to_string(outside) + ")");
  check(max_abs_difference(limit_img, solid_img) > 0.05, "the bump changes the shading");
  check(jump_solid < 1e-4,  // the limit itself: 1.5e-6 deg (OpenSubdiv in double precision)
        "the solid bump's normal is continuous across every face edge (largest jump " +
            fmt("%.1e", jump_solid) + " deg; the unbumped limit " + fmt("%.1e", jump_limit) +
            " deg)");
  check(jump_waves > 1, "the per-face waves jump at the face edges by up to " +
                            fmt("%.1f", jump_waves) + " deg (the crease shown on purpose)");
  save(a, "13_subdivision", hstack({cage_img, limit_img, solid_img, bumped}),
       "A subdivision surface: cage, limit, solid bump, per-face waves",
       "The cube's control cage, its Catmull-Clark limit surface (OpenSubdiv Far, double "
       "precision, 6 faces x 12 x 12 cells, shaded exactly per pixel), the limit bumped by a "
       "solid fbm texture (a = 0.02, a field of the point: continuous across faces, largest "
       "normal jump at a face edge " +
           fmt("%.1e", jump_solid) +
           " deg), and, on purpose, "
           "bumped by waves a = 0.012 in each face's own (u, v): they meet at the face edges with "
           "different slopes, the ptex crease running across the ball (normal jumps up to " +
           fmt("%.1f", jump_waves) + " deg).",
       {{"faces", std::to_string(limit.face_count())},
        {"limit pixels", std::to_string(limit_px)},
        {"outside the cage", std::to_string(outside)},
        {"normal jump at face edges, solid bump (deg)", fmt("%.1e", jump_solid)},
        {"normal jump at face edges, per-face waves (deg)", fmt("%.1f", jump_waves)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "13_subdivision: error: %s\n", e.what());
  return 1;
}
