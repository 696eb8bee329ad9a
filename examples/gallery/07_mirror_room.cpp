// 07 — A mirror sphere in a room. Its cube map is captured by rendering the room six times from
// the sphere's center (90° views, the sphere left out); beside the render, the six faces
// unfolded into the GL cross. Where the sphere's normal bisects the view and an axis, the
// reflection shows that axis's wall.
#include "../gallery.hpp"

using namespace gallery;

namespace {
const Vec3 kColors[6] = {{0.85, 0.2, 0.2}, {0.2, 0.7, 0.25}, {0.2, 0.35, 0.85},
                         {0.9, 0.8, 0.2},  {0.85, 0.3, 0.8}, {0.2, 0.75, 0.8}};
const char* kNames[6] = {"+x red", "-x green", "+y blue", "-y yellow", "+z magenta", "-z cyan"};
}  // namespace

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  World w;
  const Mat4 S = scale(2.0);
  const Mat4 walls[6] = {translate(Vec3(1, -1, 1)) * rotate(1, 90) * S,
                         translate(Vec3(-1, -1, 1)) * rotate(1, 90) * S,
                         translate(Vec3(-1, 1, -1)) * rotate(0, 90) * S,
                         translate(Vec3(-1, -1, -1)) * rotate(0, 90) * S,
                         translate(Vec3(-1, -1, 1)) * S,
                         translate(Vec3(-1, -1, -1)) * S};
  SolidParams checker;
  checker.kind = SolidKind::checker;
  for (int k = 0; k < 6; ++k) {
    RenderObject wall = quad(walls[k], kColors[k]);
    wall.material.solid = make_solid_field(checker);  // a checker, so directions read
    wall.material.solid_colors[0] = Vec3(1, 1, 1),
    wall.material.solid_colors[1] = Vec3(0.7, 0.7, 0.7);
    w.objects.push_back(wall);
  }
  RenderObject ball;
  ball.surface = make_surface_set(R"({"type":"sphere","radius":0.35})");
  ball.model = translate(Vec3(0, 0.25, 0));
  ball.resolution = 48;
  ball.material.reflection = Reflection::capture;
  ball.material.capture_size = std::max(32, a.size / 2);
  w.objects.push_back(ball);
  const Vec3 eye(0.0, -0.85, 0.1);
  const Mat4 view = look_at(eye, Vec3(0, 0.25, 0), Vec3(0, 0, 1)),
             proj = perspective(45, 1, 0.05, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.ambient = 1;  // flat walls: the color is the albedo
  s.cull_back = false;
  RenderStats st;
  const Image img = render(w, view, proj, s, &st);
  const CubeMap cube =
      capture_cube_map(w, view, Vec3(0, 0.25, 0), ball.material.capture_size, s, 6);
  Image cross = cube.unfolded();
  // The cross at the panel's height: nearest-neighbor scaling.
  Image cross_scaled(a.size * 4 / 3, a.size, 4);
  for (int y = 0; y < cross_scaled.height(); ++y)
    for (int x = 0; x < cross_scaled.width(); ++x)
      for (int k = 0; k < 4; ++k)
        cross_scaled.at(x, y, k) = cross.at(x * cross.width() / cross_scaled.width(),
                                            y * cross.height() / cross_scaled.height(), k);
  Checks check;
  const Vec3 center(0, 0.25, 0), v = (eye - center).normalized();
  const Vec3 axes[5] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, -1, 0}};
  const int wall_of[5] = {4, 5, 0, 1, 3};
  for (int k = 0; k < 5; ++k) {
    const Vec3 n = (v + axes[k]).norm() > 1e-9 ? Vec3((v + axes[k]).normalized()) : v;
    const Vec4 c = proj * view * (center + 0.35 * n).homogeneous();
    const int x = static_cast<int>((c.x() / c.w() + 1) * a.size / 2),
              y = static_cast<int>((c.y() / c.w() + 1) * a.size / 2);
    // The reflected wall's hue: which of its colors is closest (the checker only scales brightness).
    const Vec3 got(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2));
    int best = 0;
    double best_d = 1e9;
    for (int q = 0; q < 6; ++q) {
      const double d = (got.normalized() - kColors[q].normalized()).norm();
      if (d < best_d) best_d = d, best = q;
    }
    check(best == wall_of[k],
          std::string("reflection along ") + kNames[wall_of[k]] + " wall: sees " + kNames[best]);
  }
  save(a, "07_mirror_room", hstack({img, cross_scaled}),
       "A mirror sphere in a room, and its captured cube map",
       "The cube map is rendered six times (90 degree views) from the sphere's center, the sphere "
       "left out, " +
           std::to_string(ball.material.capture_size) +
           " pixels a face; right: its faces unfolded (-X +Z +X -Z across, +Y above, -Y below).",
       {{"cube face size", std::to_string(ball.material.capture_size)},
        {"capture + render ms",
         fmt("%.0f", st.passes_ms + st.raster_shade_ms + st.geometry_ms + st.tessellate_ms)}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "07_mirror_room: error: %s\n", e.what());
  return 1;
}
