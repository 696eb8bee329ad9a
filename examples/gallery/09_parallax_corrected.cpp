// 09 — The off-center drawback of cube maps, and its cure. A mirror ball sits near a corner of
// a room; the room's cube map was captured at the room's center. Left: the plain lookup uses
// r alone, as if the ball were at the center — the reflected walls are in the wrong places.
// Right: the box-projected (parallax-corrected) lookup intersects the reflected ray with the
// room's box first, and the reflection lands where ray tracing says it must.
#include "../gallery.hpp"

using namespace gallery;

namespace {
const Vec3 kColors[6] = {{0.85, 0.2, 0.2}, {0.2, 0.7, 0.25}, {0.2, 0.35, 0.85},
                         {0.9, 0.8, 0.2},  {0.85, 0.3, 0.8}, {0.2, 0.75, 0.8}};

int closest_wall(const Vec3& c) {
  int best = 0;
  double bd = 1e9;
  for (int q = 0; q < 6; ++q) {
    const double d = (c.normalized() - kColors[q].normalized())
                         .norm();  // hue: the checker only scales brightness
    if (d < bd) bd = d, best = q;
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  // The room [−2, 2] × [−2, 2] × [−1, 1.5].
  const Vec3 lo(-2, -2, -1), hi(2, 2, 1.5), ext = hi - lo;
  World room;
  SolidParams checker;
  checker.kind = SolidKind::checker;
  checker.size = 0.25;
  const auto wall = [&](const Mat4& m, int k) {
    RenderObject o = quad(m, kColors[k]);
    o.material.solid = make_solid_field(checker);
    o.material.solid_colors[0] = Vec3(1, 1, 1), o.material.solid_colors[1] = Vec3(0.72, 0.72, 0.72);
    room.objects.push_back(o);
  };
  wall(translate(Vec3(hi.x(), lo.y(), hi.z())) * rotate(1, 90) * scale(Vec3(ext.z(), ext.y(), 1)),
       0);  // +x
  wall(translate(Vec3(lo.x(), lo.y(), hi.z())) * rotate(1, 90) * scale(Vec3(ext.z(), ext.y(), 1)),
       1);  // −x
  wall(translate(Vec3(lo.x(), hi.y(), lo.z())) * rotate(0, 90) * scale(Vec3(ext.x(), ext.z(), 1)),
       2);  // +y
  wall(translate(Vec3(lo.x(), lo.y(), lo.z())) * rotate(0, 90) * scale(Vec3(ext.x(), ext.z(), 1)),
       3);                                                                              // −y
  wall(translate(Vec3(lo.x(), lo.y(), hi.z())) * scale(Vec3(ext.x(), ext.y(), 1)), 4);  // +z
  wall(translate(Vec3(lo.x(), lo.y(), lo.z())) * scale(Vec3(ext.x(), ext.y(), 1)), 5);  // −z
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.ambient = 1;
  s.cull_back = false;
  s.target = RenderTarget::float32;
  const Vec3 center = 0.5 * (lo + hi);
  const Vec3 eye(-0.3, -1.6, 0.6), ball_at(1.1, 0.9, -0.3);
  const Mat4 view = look_at(eye, ball_at, Vec3(0, 0, 1)), proj = perspective(40, 1, 0.05, 20);
  const CubeMap captured = capture_cube_map(room, view, center, 128, s);
  std::array<Image, 6> faces;
  for (int f = 0; f < 6; ++f) faces[static_cast<std::size_t>(f)] = captured.face(f);
  const auto plain = std::make_shared<CubeMap>(faces);
  const auto projected = std::make_shared<CubeMap>(faces, BoxProjection{lo, hi, center});
  RenderObject ball;
  const double R = 0.5;
  ball.surface = make_surface_set(R"({"type":"sphere","radius":0.5})");
  ball.model = translate(ball_at);
  ball.resolution = 48;
  ball.material.reflection = Reflection::environment;
  std::vector<Image> renders;
  for (const EnvironmentPtr& env : {EnvironmentPtr(plain), EnvironmentPtr(projected)}) {
    World w = room;
    ball.material.environment = env;
    w.objects.push_back(ball);
    renders.push_back(render(w, view, proj, s));
  }
  // Ray-trace each ball pixel: the wall the reflected ray really hits.
  int n = 0, right_plain = 0, right_projected = 0;
  for (int y = 0; y < a.size; ++y)
    for (int x = 0; x < a.size; ++x) {
      const Vec3 d = pixel_ray(view, proj, x, y, a.size, a.size);
      const Vec3 oc = eye - ball_at;
      const double b = oc.dot(d), c = oc.squaredNorm() - R * R, disc = b * b - c;
      if (disc < 0.02 * R * R) continue;  // misses, or grazes the silhouette
      const Vec3 p = eye + (-b - std::sqrt(disc)) * d, nrm = (p - ball_at) / R;
      const Vec3 r = d - 2 * d.dot(nrm) * nrm;
      double t = 1e30;
      int wall_hit = -1;
      for (int k = 0; k < 3; ++k) {
        if (r[k] > 0 && (hi[k] - p[k]) / r[k] < t) t = (hi[k] - p[k]) / r[k], wall_hit = 2 * k;
        if (r[k] < 0 && (lo[k] - p[k]) / r[k] < t) t = (lo[k] - p[k]) / r[k], wall_hit = 2 * k + 1;
      }
      // Skip pixels whose reflected ray lands within 4 % of the room's size of a wall's edge.
      const Vec3 h = p + t * r;
      int near_edge = 0;
      for (int k = 0; k < 3; ++k) near_edge += std::min(h[k] - lo[k], hi[k] - h[k]) < 0.04 * ext[k];
      if (near_edge >= 2) continue;
      ++n;
      right_plain += closest_wall(Vec3(renders[0].at(x, y, 0), renders[0].at(x, y, 1),
                                       renders[0].at(x, y, 2))) == wall_hit;
      right_projected += closest_wall(Vec3(renders[1].at(x, y, 0), renders[1].at(x, y, 1),
                                           renders[1].at(x, y, 2))) == wall_hit;
    }
  const double fp = 100.0 * right_plain / std::max(n, 1),
               fq = 100.0 * right_projected / std::max(n, 1);
  Checks check;
  check(n > a.size * a.size / 30, "the ball covers " + std::to_string(n) + " ray-traced pixels");
  check(fq > 99, "box-projected: the reflected wall is the ray-traced one at " + fmt("%.1f", fq) +
                     " % of pixels");
  check(fp < fq - 10, "plain cube map: only " + fmt("%.1f", fp) + " %");
  save(a, "09_parallax_corrected", hstack({renders[0], renders[1]}),
       "An off-center mirror ball: plain vs parallax-corrected cube map",
       "The cube map is captured at the room's center; the ball is near a corner. Left: lookup by "
       "r alone. Right: box "
       "projection (the reflected ray is intersected with the room's box). Pixels reflecting the "
       "wall that ray tracing "
       "hits: plain " +
           fmt("%.1f", fp) + " %, corrected " + fmt("%.1f", fq) + " %.",
       {{"plain: right wall", fmt("%.1f", fp) + " %"},
        {"corrected: right wall", fmt("%.1f", fq) + " %"}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "09_parallax_corrected: error: %s\n", e.what());
  return 1;
}
