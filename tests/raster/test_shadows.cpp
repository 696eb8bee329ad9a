// Shadow maps and the bump-terminator term (issue 19).
#include <cmath>

#include <catch2/catch.hpp>

#include "test_common.hpp"
#include "wrinkle/core/limits.hpp"
#include "wrinkle/raster/renderer.hpp"
#include "wrinkle/scene/scene.hpp"

using namespace wrinkle;

namespace {

// A floor (z = 0, 4 x 4) and a ball of radius 0.6 at (0, 0, 1), Lambert, ambient 0.2.
struct Stage {
  World w;
  Mat4 view = look_at(Vec3(0, -4, 3), Vec3(0, 0, 0.3), Vec3(0, 0, 1));
  Mat4 proj = perspective(40, 4.0 / 3, 0.5, 20);
  RenderSettings s;
  Vec3 ball = Vec3(0, 0, 1);
  double radius = 0.6;
  Stage() {
    RenderObject floor;
    floor.surface = make_surface_set(R"({"type":"plane"})");
    floor.model = translate(Vec3(-2, -2, 0)) * Eigen::Affine3d(Eigen::Scaling(4.0)).matrix();
    floor.resolution = 4;
    floor.material.shading = ShadingModel::lambert;
    floor.material.albedo = Vec3(0.8, 0.8, 0.8);
    RenderObject b;
    b.surface = make_surface_set(R"({"type":"sphere","radius":0.6})");
    b.model = translate(ball);
    b.resolution = 48;
    b.material.shading = ShadingModel::lambert;
    b.material.albedo = Vec3(0.9, 0.4, 0.2);
    w.objects = {floor, b};
    s.width = 160, s.height = 120;
    s.ambient = 0.2;
    s.clear = Vec4(0, 0, 0, 1);
    s.target = RenderTarget::float32;
  }
  // The floor point under pixel (x, y), if the pixel's ray meets the floor square.
  bool floor_point(int x, int y, Vec3& p) const {
    const double t = std::tan(20 * kPi / 180);
    const Vec3 d_eye((2 * (x + 0.5) / s.width - 1) * t * s.width / s.height,
                     (2 * (y + 0.5) / s.height - 1) * t, -1);
    const Mat4 inv = view.inverse();
    const Vec3 o = inv.block<3, 1>(0, 3), d = inv.block<3, 3>(0, 0) * d_eye;
    if (!(d.z() < 0)) return false;
    p = o - o.z() / d.z() * d;
    return std::abs(p.x()) < 1.95 && std::abs(p.y()) < 1.95;
  }
  // The distance from the ball's center to the segment from p towards the light, less the
  // radius: < 0 blocked, > 0 lit.
  double clearance(const Vec3& p, const Vec3& light_world, bool directional) const {
    const Vec3 to = directional ? Vec3(light_world.normalized()) : Vec3(light_world - p);
    const double len = directional ? 1e9 : to.norm();
    const Vec3 u = to.normalized();
    const double t = std::clamp((ball - p).dot(u), 0.0, len);
    return (p + t * u - ball).norm() - radius;
  }
};

// Checks the floor's shadow against the blocked rays; returns the shadowed pixel count.
int check_floor(const Stage& st, const Light& light, double margin) {
  World lit = st.w, shadowed = st.w;
  Light l = light;
  lit.lights = {l};
  l.shadow = true;
  shadowed.lights = {l};
  const Image a = render(lit, st.view, st.proj, st.s), b = render(shadowed, st.view, st.proj, st.s);
  const Mat4 inv = st.view.inverse();
  const Vec3 lw = light.directional ? Vec3(inv.block<3, 3>(0, 0) * light.position)
                                    : Vec3((inv * light.position.homogeneous()).head<3>());
  int in_shadow = 0, lit_count = 0;
  for (int y = 0; y < st.s.height; ++y)
    for (int x = 0; x < st.s.width; ++x) {
      Vec3 p;
      if (!st.floor_point(x, y, p)) continue;
      const double c = st.clearance(p, lw, light.directional);
      const bool floor_visible = a.at(x, y, 0) == a.at(x, y, 1);  // gray: the floor, not the ball
      if (!floor_visible) continue;
      if (c > margin) {
        REQUIRE(b.at(x, y, 0) == a.at(x, y, 0));  // fully lit: bit for bit the unshadowed frame
        ++lit_count;
      } else if (c < -margin) {
        REQUIRE(b.at(x, y, 0) == Approx(0.2 * 0.8).margin(1e-6));  // ambient only
        ++in_shadow;
      }
    }
  CHECK(lit_count > 2000);
  return in_shadow;
}

}  // namespace

TEST_CASE("A directional light's shadow falls where the ray to the light is blocked",
          "[shadow][issue19]") {
  Stage st;
  Light l;
  l.directional = true;
  l.position = (st.view.block<3, 3>(0, 0) * Vec3(0.4, 0.3, 1).normalized()).normalized();
  l.shadow_map_size = 1024;
  // The margin: bilinear PCF's reach (1 texel of a map spanning the ~6-unit scene box) plus
  // the floor pixel's own size, in world units of ray clearance.
  const int n = check_floor(st, l, 0.03);
  INFO(n << " floor pixels in shadow");
  CHECK(n > 300);
}

TEST_CASE("A point light's cube shadow map falls where the ray to the light is blocked",
          "[shadow][issue19]") {
  Stage st;
  Light l;
  l.position = (st.view * Vec3(0.8, 0.5, 2.6).homogeneous()).head<3>();
  l.shadow_map_size = 512;
  const int n = check_floor(st, l, 0.03);
  INFO(n << " floor pixels in shadow");
  CHECK(n > 300);
}

TEST_CASE("The bump-terminator term removes bumped light beyond the geometric terminator",
          "[shadow][issue19]") {
  Stage st;
  st.w.objects.erase(st.w.objects.begin());  // the ball alone
  RenderObject& b = st.w.objects[0];
  b.bump = make_displacement(R"({"type":"waves","amplitude":0.03,"fu":12,"fv":8})");
  b.material.shading = ShadingModel::lambert;
  Light l;
  l.directional = true;
  l.position = (st.view.block<3, 3>(0, 0) * Vec3(1, 0.2, 0.1).normalized()).normalized();
  st.w.lights = {l};
  const Image plain = render(st.w, st.view, st.proj, st.s);
  b.material.bump_terminator = true;
  const Image fixed = render(st.w, st.view, st.proj, st.s);
  // Without a bump the term is 1: the same image.
  RenderObject smooth = b;
  smooth.bump = nullptr;
  World ws = st.w;
  ws.objects = {smooth};
  const Image s0 = render(ws, st.view, st.proj, st.s);
  ws.objects[0].material.bump_terminator = false;
  const Image s1 = render(ws, st.view, st.proj, st.s);
  double worst = 0;
  for (int y = 0; y < st.s.height; ++y)
    for (int x = 0; x < st.s.width; ++x)
      worst = std::max(worst, static_cast<double>(std::abs(s0.at(x, y, 0) - s1.at(x, y, 0))));
  CHECK(worst < 1e-12);
  // With it: every pixel is at most as bright (G' <= 1), some much darker, and beyond the
  // geometric terminator only the ambient is left, where the plain bump still catches light.
  int darker = 0, beyond_lit_plain = 0;
  const Vec3 Lw = (st.view.inverse().block<3, 3>(0, 0) * l.position).normalized();
  for (int y = 0; y < st.s.height; ++y)
    for (int x = 0; x < st.s.width; ++x) {
      REQUIRE(fixed.at(x, y, 0) <= plain.at(x, y, 0) + 1e-6f);
      darker += fixed.at(x, y, 0) < plain.at(x, y, 0) - 0.02f;
    }
  // The terminator's geometric side: the ball's rim points with n_g . L < -0.05, sampled where
  // the camera sees them (front-facing) — checked through the rendered pixels by their ray.
  const Mat4 inv = st.view.inverse();
  const Vec3 o = inv.block<3, 1>(0, 3);
  const double t = std::tan(20 * kPi / 180);
  for (int y = 0; y < st.s.height; ++y)
    for (int x = 0; x < st.s.width; ++x) {
      const Vec3 d = (inv.block<3, 3>(0, 0) *
                      Vec3((2 * (x + 0.5) / st.s.width - 1) * t * st.s.width / st.s.height,
                           (2 * (y + 0.5) / st.s.height - 1) * t, -1))
                         .normalized();
      const Vec3 oc = o - st.ball;
      const double bq = oc.dot(d), cq = oc.squaredNorm() - st.radius * st.radius;
      if (bq * bq - cq < 0.01) continue;  // misses the ball (or grazes its outline)
      const Vec3 hit = o + (-bq - std::sqrt(bq * bq - cq)) * d;
      const Vec3 ng = (hit - st.ball).normalized();
      if (ng.dot(Lw) > -0.05) continue;
      REQUIRE(fixed.at(x, y, 0) == Approx(0.2 * 0.9).margin(1e-6));
      beyond_lit_plain += plain.at(x, y, 0) > 0.2 * 0.9 + 0.02;
    }
  CHECK(darker > 50);
  CHECK(beyond_lit_plain > 20);  // what the term fixes
}

TEST_CASE("Shadow settings are checked", "[shadow][spec][issue19]") {
  const auto scene = [](const std::string& light) {
    return make_scene(R"({"camera":{"view":[{"translate":[0,0,-4]}]},"lights":[)" + light +
                      R"(],"objects":[{"surface":{"type":"sphere","radius":1}}],
                       "settings":{"width":8,"height":8}})");
  };
  CHECK(scene(R"({"position":[1,1,1],"shadow":true})").world.lights[0].shadow);
  CHECK(scene(R"({"position":[1,1,1],"shadow":true,"shadow_map_size":64})")
            .world.lights[0]
            .shadow_map_size == 64);
  CHECK_THROWS_AS(scene(R"({"position":[1,1,1],"shadow":1})"), SpecError);
  CHECK_THROWS_AS(scene(R"({"position":[1,1,1],"shadow":true,"shadow_map_size":0})"), SpecError);
  Scene s = scene(R"({"position":[1,1,1],"shadow":true})");
  s.world.lights[0].shadow_map_size = 20000;
  CHECK_THROWS_AS(render(s), ArgumentError);
}

TEST_CASE("Shadow maps over the memory budget are refused before they are made",
          "[shadow][limits][issue19]") {
  struct Restore {
    ~Restore() { set_memory_budget(0); }
  } restore;
  Scene s = make_scene(R"({"camera":{"view":[{"translate":[0,0,-4]}]},
    "lights":[{"position":[1,1,1],"shadow":true,"shadow_map_size":512}],
    "objects":[{"surface":{"type":"sphere","radius":1}}],"settings":{"width":8,"height":8}})");
  // A point light's cube map: six faces of 512² floats, 6 MiB, the whole budget: the sphere's
  // tessellation and framebuffer pass alone, and not beside the map.
  set_memory_budget(std::size_t{6} << 20);
  s.world.lights[0].shadow = false;
  CHECK_NOTHROW(render(s));
  s.world.lights[0].shadow = true;
  CHECK_THROWS_WITH(render(s), Catch::Contains("tessellations, framebuffer and shadow maps"));
  s.world.lights[0].directional = true;  // one face: 1 MiB
  CHECK_NOTHROW(render(s));
}
