#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include <catch2/catch.hpp>

#include "test_common.hpp"
#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/raster/renderer.hpp"
#include "wrinkle/scene/scene.hpp"

using namespace wrinkle;

namespace {

RenderObject plane_object(const DisplacementPtr& bump, NormalMethod method) {
  RenderObject o;
  o.surface = make_surface_set(R"({"type":"plane"})");
  o.bump = bump;
  o.material.albedo = Vec3(0.8, 0.45, 0.25);
  o.material.bump_method = method;
  o.model = translate(Vec3(-0.5, -0.5, 0));  // the unit square centerd on the axis
  o.resolution = 2;
  return o;
}

}  // namespace

TEST_CASE("A plane lit head-on gives Kd (n·L) exactly", "[render]") {
  const Mat4 view = translate(Vec3(0, 0, -2)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s;
  s.target = RenderTarget::float32;  // exact values, not 8-bit ones
  s.width = s.height = 64;
  s.ambient = 0;
  s.clear = Vec4(0, 0, 0, 0);  // alpha 0 marks pixels no object covers
  const Light head_on{Vec3(0, 0, 1), Vec3(1, 1, 1), true};
  const Image img = render({plane_object(nullptr, NormalMethod::none)}, view, proj, {head_on}, s);
  int covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      if (img.at(x, y, 3) == 0) continue;
      ++covered;
      CHECK(img.at(x, y, 0) == 0.8f);
      CHECK(img.at(x, y, 1) == 0.45f);
      CHECK(img.at(x, y, 2) == 0.25f);
    }
  // The square spans 1 / (2 tan 20° · 2) of the view: about 43 % of the width.
  CHECK(covered == Approx(64 * 64 * std::pow(1 / (4 * std::tan(20 * kPi / 180)), 2)).epsilon(0.05));
  // Tilting the light by 60° halves the brightness.
  const Light tilted{Vec3(0, std::sin(60 * kPi / 180), std::cos(60 * kPi / 180)), Vec3(1, 1, 1),
                     true};
  const Image half = render({plane_object(nullptr, NormalMethod::none)}, view, proj, {tilted}, s);
  CHECK(half.at(32, 32, 0) == Approx(0.4).epsilon(1e-6));
}

TEST_CASE("Exact and first-order bump renders converge as O(eps^2)", "[render]") {
  // A sphere with a waves bump, shaded per pixel by each method; the mean image difference
  // must fall with the square of the amplitude.
  const Mat4 view = translate(Vec3(0, 0, -3.5)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s;
  s.target = RenderTarget::float32;  // exact values, not 8-bit ones
  s.width = s.height = 96;
  const std::vector<Light> lights = {{Vec3(3, 4, 2), Vec3(1, 1, 1), false}};
  std::vector<double> eps, diff;
  // Small amplitudes: at a = 0.02 the bump's slope a·2π·6 ≈ 0.75 is far from the asymptotic
  // regime (the slope measured there is 1.83); at 0.004 … 0.001 it is 2.009.
  for (double e : {0.004, 0.002, 0.001}) {
    RenderObject o;
    o.surface = make_surface_set(R"({"type":"sphere","radius":1})");
    o.bump = std::make_shared<Waves>(e, 6, 4);
    o.material.specular = 0.3;
    o.resolution = 24;
    o.material.bump_method = NormalMethod::exact;
    const Image a = render({o}, view, proj, lights, s);
    o.material.bump_method = NormalMethod::first_order;
    const Image b = render({o}, view, proj, lights, s);
    double sum = 0;
    for (int y = 0; y < 96; ++y)
      for (int x = 0; x < 96; ++x)
        for (int c = 0; c < 3; ++c)
          sum += std::abs(static_cast<double>(a.at(x, y, c)) - b.at(x, y, c));
    eps.push_back(e);
    diff.push_back(sum);
  }
  INFO("image differences " << diff[0] << ", " << diff[1] << ", " << diff[2]);
  CHECK(diff[2] > 0);
  CHECK(loglog_slope(eps, diff) == Approx(2).margin(0.05));
}

TEST_CASE("The nearer object hides the farther one", "[render]") {
  const Mat4 view = translate(Vec3(0, 0, -3)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s;
  s.target = RenderTarget::float32;  // exact values, not 8-bit ones
  s.width = s.height = 32;
  s.ambient = 1;  // color = Kd: identifies the object
  RenderObject near_plane = plane_object(nullptr, NormalMethod::none), far_plane = near_plane;
  near_plane.material.albedo = Vec3(1, 0, 0);
  far_plane.material.albedo = Vec3(0, 0, 1);
  Mat4 scale = Mat4::Identity();
  scale(0, 0) = scale(1, 1) = 2;
  far_plane.model = translate(Vec3(-1, -1, -1)) * scale;  // twice as large, and behind
  for (const auto& order : {std::vector<RenderObject>{near_plane, far_plane},
                            std::vector<RenderObject>{far_plane, near_plane}}) {
    const Image img = render(order, view, proj, {}, s);
    CHECK(img.at(16, 16, 0) == 1.0f);  // center: the near plane, whatever the drawing order
    CHECK(img.at(16, 16, 2) == 0.0f);
  }
}

namespace {

// A world of several kinds of object: bumped torus, textured plane, reflective sphere in a
// lat-long environment, a translucent square.
World mixed_world() {
  World w;
  Image env(32, 16, 4);
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 32; ++i)
      for (int c = 0; c < 4; ++c)
        env.at(i, j, c) = static_cast<float>(c == 3 ? 1.0 : 0.2 + 0.6 * ((i / 4 + j / 4 + c) % 2));
  w.environment = std::make_shared<LatLongMap>(env);
  RenderObject torus;
  torus.surface = make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  torus.bump = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":20,"fv":20})");
  torus.material.specular = 0.5;
  torus.model = rotate(0, -60);
  torus.resolution = 40, torus.resolution_v = 16;
  w.objects.push_back(torus);
  RenderObject floor = plane_object(nullptr, NormalMethod::none);
  Image tex(4, 4, 3);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) tex.at(i, j, c) = static_cast<float>((i + j + c) % 2);
  floor.material.texture = std::make_shared<Texture>(tex);
  floor.model = translate(Vec3(-2, -2, -1)) * Eigen::Affine3d(Eigen::Scaling(4.0)).matrix();
  w.objects.push_back(floor);
  RenderObject ball;
  ball.surface = make_surface_set(R"({"type":"sphere","radius":0.3})");
  ball.material.reflection = Reflection::environment;
  ball.material.reflectivity = 0.7;
  ball.model = translate(Vec3(1.2, 0.8, 0.2));
  w.objects.push_back(ball);
  RenderObject glass = plane_object(nullptr, NormalMethod::none);
  glass.material.albedo = Vec3(0.2, 0.9, 0.3);
  glass.material.opacity = 0.4;
  glass.model = translate(Vec3(-0.8, -0.6, 0.8));
  w.objects.push_back(glass);
  w.lights = {{Vec3(3, 4, 2), Vec3(1, 1, 1), false}, {Vec3(-1, 0.5, 1), Vec3(0.3, 0.3, 0.4), true}};
  return w;
}

}  // namespace

TEST_CASE("Renders are bit-identical at 1, 2 and 3 threads", "[render]") {
  const World w = mixed_world();
  const Mat4 view = translate(Vec3(0, 0, -4.5)), proj = perspective(40, 1.5, 0.5, 20);
  RenderSettings s;
  s.width = 150, s.height = 100;  // tiles of 64: a partial column and row
  s.background_environment = true;
  Image ref;
  for (RenderTarget target : {RenderTarget::rgba8, RenderTarget::float32})
    for (int threads : {1, 2, 3}) {
      s.target = target;
      s.threads = threads;
      const Image img = render(w, view, proj, s);
      if (threads == 1) {
        ref = img;
        continue;
      }
      INFO("threads " << threads);
      CHECK(std::equal(img.data(), img.data() + 150 * 100 * 4, ref.data()));
    }
  // The scene is not trivial: every object is visible.
  RenderStats st;
  render(w, view, proj, s, &st);
  CHECK(st.fragments_shaded > 4000);
  CHECK(st.triangles > 1000);
}

TEST_CASE("A tile no triangle touches holds what its samples would resolve to",
          "[render][msaa][issue19]") {
  // The torus in the left of a 320 x 192 image (tiles of 64: most of them empty), once as it
  // is and once with a translucent square behind the camera, which draws nothing but sends
  // every tile through its samples, the blending and the resolve.
  World fast = mixed_world();
  fast.objects.pop_back();  // the translucent square
  fast.objects.resize(1);   // the torus alone
  fast.objects[0].model = translate(Vec3(-2.2, 0, 0)) * rotate(0, -60);
  World full = fast;
  RenderObject hidden = plane_object(nullptr, NormalMethod::none);
  hidden.material.opacity = 0.5;
  hidden.model = translate(Vec3(0, 0, 8));  // behind the camera at z = 4.5
  full.objects.push_back(hidden);
  const Mat4 view = translate(Vec3(0, 0, -4.5)), proj = perspective(40, 320.0 / 192, 0.5, 20);
  RenderSettings s;
  s.width = 320, s.height = 192;
  s.clear = Vec4(0.2, 0.4, 0.9, 0.6);
  for (bool env : {false, true})
    for (RenderTarget target : {RenderTarget::rgba8, RenderTarget::float32})
      for (bool srgb : {false, true})
        for (int samples : {1, 4}) {
          if (srgb && target == RenderTarget::float32) continue;
          s.background_environment = env, s.target = target, s.framebuffer_srgb = srgb;
          s.samples = samples;
          INFO("environment " << env << ", float " << (target == RenderTarget::float32) << ", sRGB "
                              << srgb << ", samples " << samples);
          RenderStats st;
          const Image a = render(fast, view, proj, s, &st), b = render(full, view, proj, s);
          CHECK(st.fragments_shaded > 2000);  // the torus is drawn
          CHECK(std::equal(a.data(), a.data() + 320 * 192 * 4, b.data()));
          // and the right part of the image is background, varying with the environment
          CHECK((a.at(300, 20, 0) != a.at(300, 170, 0) || a.at(300, 20, 1) != a.at(300, 170, 1)) ==
                env);
        }
}

TEST_CASE("Translucent objects blend with GL's 8-bit arithmetic, back to front", "[render]") {
  const Mat4 view = translate(Vec3(0, 0, -2)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s;
  s.width = s.height = 64;
  s.ambient = 1;  // color = Kd exactly
  s.clear = Vec4(0, 0, 1, 1);
  RenderObject red = plane_object(nullptr, NormalMethod::none), green = red;
  red.material.albedo = Vec3(1, 0, 0);
  red.material.opacity = 0.5;
  green.material.albedo = Vec3(0, 1, 0);
  green.material.opacity = 0.25;
  red.model = translate(Vec3(-0.6, -0.5, 0.1));     // nearer, shifted left
  green.model = translate(Vec3(-0.4, -0.5, -0.1));  // farther, shifted right
  BlendState over;
  over.src_rgb = over.src_alpha = BlendFactor::src_alpha;
  over.dst_rgb = over.dst_alpha = BlendFactor::one_minus_src_alpha;
  const Rgba8 clear8 = {0, 0, 255, 255}, red8 = {255, 0, 0, 128}, green8 = {0, 255, 0, 64};
  const Rgba8 over_red = blend8(over, red8, clear8), over_green = blend8(over, green8, clear8);
  const Rgba8 sorted = blend8(over, red8, over_green), unsorted = blend8(over, green8, over_red);
  const auto px = [](const Image& img, int x, int y) {
    Rgba8 c;
    for (int k = 0; k < 4; ++k)
      c[static_cast<std::size_t>(k)] =
          static_cast<std::uint8_t>(std::lround(img.at(x, y, k) * 255));
    return c;
  };
  // Drawn in the "wrong" order (near first): sorting puts the far one first.
  const Image a = render({red, green}, view, proj, {}, s);
  s.sort_translucent = false;
  const Image b = render({red, green}, view, proj, {}, s);
  int both = 0, differ_outside = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const Rgba8 ca = px(a, x, y), cb = px(b, x, y);
      if (ca == sorted) {
        ++both;
        CHECK(cb == unsorted);
      } else {
        differ_outside += ca != cb;
        CHECK((ca == over_red || ca == over_green || ca == clear8));
      }
    }
  CHECK(both > 200);
  CHECK(differ_outside == 0);  // sorting changes only where the two overlap
  CHECK(sorted != unsorted);
}

TEST_CASE("True displacement moves the silhouette, bump mapping does not", "[render]") {
  // A unit sphere displaced by the constant d = 0.25 is a sphere of radius 1.25: its image is a
  // disc of the radius the projection of that sphere gives; bump mapping keeps radius 1.
  const double dist = 6;
  const Mat4 view = translate(Vec3(0, 0, -dist)), proj = perspective(30, 1, 0.5, 20);
  RenderSettings s;
  s.width = s.height = 200;
  s.clear = Vec4(0, 0, 0, 0);
  RenderObject o;
  o.surface = make_surface_set(R"({"type":"sphere","radius":1})");
  o.bump = make_displacement(R"({"type":"constant","value":0.25})");
  o.resolution = 96;
  for (bool displace : {false, true}) {
    o.displace = displace;
    const Image img = render({o}, view, proj, {}, s);
    int covered = 0;
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x) covered += img.at(x, y, 3) > 0;
    const double R = displace ? 1.25 : 1.0;
    // The cone tangent to a sphere of radius R at distance D has half-angle asin(R/D).
    const double r_px = std::tan(std::asin(R / dist)) / std::tan(15 * kPi / 180) * 100;
    INFO("displace " << displace);
    CHECK(covered == Approx(kPi * r_px * r_px).epsilon(0.01));
  }
  o.bump = nullptr;
  CHECK_THROWS_WITH(render({o}, view, proj, {}, s), Catch::Contains("no bump"));
}

TEST_CASE("Lambert and Phong shading follow their formulas", "[render]") {
  const Mat4 view = translate(Vec3(0, 0, -2)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s;
  s.target = RenderTarget::float32;
  s.width = s.height = 65;  // pixel 32 has its center on the axis
  s.ambient = 0.05;
  RenderObject o = plane_object(nullptr, NormalMethod::none);
  o.material.specular = 0.3;
  o.material.shininess = 10;
  o.material.albedo = Vec3(0.5, 0.3, 0.2);  // small enough that nothing clamps
  const Vec3 light(0.5, 0.8, 1.0);          // eye space, a point light
  const int x = 40, y = 28;
  // The point of the plane z = −2 (eye space) seen through pixel (x, y).
  const double t = std::tan(20 * kPi / 180);
  const Vec3 dir((2 * (x + 0.5) / 65 - 1) * t, (2 * (y + 0.5) / 65 - 1) * t, -1);
  const Vec3 P = 2 * dir, n(0, 0, 1), L = (light - P).normalized(), V = (-P).normalized();
  const double nl = n.dot(L);
  const Vec3 Kd = o.material.albedo;
  for (ShadingModel m : {ShadingModel::lambert, ShadingModel::phong, ShadingModel::blinn_phong}) {
    o.material.shading = m;
    const Image img = render({o}, view, proj, {{light, Vec3(1, 1, 1), false}}, s);
    double spec = 0;
    if (m == ShadingModel::phong) spec = 0.3 * std::pow((2 * nl * n - L).dot(V), 10);
    if (m == ShadingModel::blinn_phong) spec = 0.3 * std::pow(n.dot((L + V).normalized()), 10);
    for (int c = 0; c < 3; ++c) {
      REQUIRE(0.05 * Kd[c] + nl * Kd[c] + spec < 1);
      CHECK(img.at(x, y, c) == Approx(0.05 * Kd[c] + nl * Kd[c] + spec).epsilon(1e-6));
    }
    if (m != ShadingModel::lambert) CHECK(spec > 0.01);  // the highlight is in the test
  }
}

TEST_CASE("An albedo texture lands on the face's (u, v)", "[render]") {
  const Mat4 view = translate(Vec3(0, 0, -2)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s;
  s.target = RenderTarget::float32;
  s.width = s.height = 64;
  s.ambient = 1;
  s.clear = Vec4(0, 0, 0, 0);
  RenderObject o = plane_object(nullptr, NormalMethod::none);
  o.material.albedo = Vec3(1, 1, 1);
  Image tex(2, 2, 3);  // (0,0) red, (1,0) green, (0,1) blue, (1,1) white
  const Vec3 colors[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c) tex.at(k % 2, k / 2, c) = static_cast<float>(colors[k][c]);
  o.material.texture = std::make_shared<Texture>(tex);
  o.material.sampler = {Wrap::clamp_to_edge, Wrap::clamp_to_edge, Filter::nearest};
  const Image img = render({o}, view, proj, {}, s);
  // The square spans ±0.5 at distance 2: pixels 32 ± 21.9. Quadrant centers at 32 ± 11.
  const int at[4][2] = {{21, 21}, {43, 21}, {21, 43}, {43, 43}};
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c)
      CHECK(img.at(at[k][0], at[k][1], c) == static_cast<float>(colors[k][c]));
}

TEST_CASE("A mirror sphere shows the environment in the reflected direction", "[render]") {
  // Lat-long environment of a smooth field; at each pixel of the sphere r = reflect(v, n) is
  // known from the ray–sphere intersection; the rendered color equals the map there.
  Image env(256, 128, 4);
  for (int j = 0; j < 128; ++j)
    for (int i = 0; i < 256; ++i) {
      const Vec3 d = lat_long_direction((i + 0.5) / 256, (j + 0.5) / 128);
      for (int c = 0; c < 3; ++c) env.at(i, j, c) = static_cast<float>(0.5 + 0.4 * d[c]);
      env.at(i, j, 3) = 1;
    }
  World w;
  w.environment = std::make_shared<LatLongMap>(env);
  RenderObject ball;
  ball.surface = make_surface_set(R"({"type":"sphere","radius":1})");
  ball.resolution = 48;
  ball.material.reflection = Reflection::environment;
  ball.material.reflectivity = 1;
  w.objects.push_back(ball);
  const double D = 4;
  const Mat4 view =
      rotate(0, -90) * translate(Vec3(0, D, 0));  // at (0, −4, 0) looking along +y, z up
  RenderSettings s;
  s.target = RenderTarget::float32;
  s.width = s.height = 96;
  const Image img = render(w, view, perspective(40, 1, 0.5, 20), s);
  const Mat4 inv = view.inverse();
  const Vec3 eye = inv.block<3, 1>(0, 3);
  int checked = 0;
  double worst = 0;
  const double t = std::tan(20 * kPi / 180);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const Vec3 d_eye((2 * (x + 0.5) / 96 - 1) * t, (2 * (y + 0.5) / 96 - 1) * t, -1);
      const Vec3 d = (inv.block<3, 3>(0, 0) * d_eye).normalized();
      const double b = eye.dot(d), c = eye.squaredNorm() - 1, disc = b * b - c;
      if (disc < 0.05) continue;  // misses, or grazes the silhouette
      const Vec3 p = eye + (-b - std::sqrt(disc)) * d, n = p;
      const Vec3 r = d - 2 * d.dot(n) * n;
      ++checked;
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::abs(img.at(x, y, k) - (0.5 + 0.4 * r[k])));
    }
  CHECK(checked > 1500);
  CHECK(
      worst <
      0.01);  // bilinear lookup of a 256 × 128 map (the exact per-pixel normal: no tessellation error)
}

TEST_CASE("The two-pass planar mirror reflects what lies in front of it", "[render]") {
  // A mirror square in z = 0 and a red ball above it, seen obliquely: mirror pixels whose
  // reflected ray hits the ball are red, those whose ray misses show the clear color.
  World w;
  RenderObject mirror = plane_object(nullptr, NormalMethod::none);
  mirror.model = translate(Vec3(-2, -2, 0)) * Eigen::Affine3d(Eigen::Scaling(4.0)).matrix();
  mirror.material.reflection = Reflection::planar_mirror;
  mirror.material.reflectivity = 1;
  RenderObject ball;
  ball.surface = make_surface_set(R"({"type":"sphere","radius":0.5})");
  ball.model = translate(Vec3(0, 0.8, 0.7));
  ball.material.albedo = Vec3(1, 0, 0);
  ball.resolution = 48;
  w.objects = {mirror, ball};
  const Mat4 view = look_at(Vec3(0, -3, 1.5), Vec3(0, 0.5, 0), Vec3(0, 0, 1));
  RenderSettings s;
  s.target = RenderTarget::float32;
  s.width = s.height = 96;
  s.ambient = 1;  // the ball is flat red
  s.clear = Vec4(0, 0, 1, 1);
  const Image img = render(w, view, perspective(50, 1, 0.1, 20), s);
  const Mat4 inv = view.inverse();
  const Vec3 eye = inv.block<3, 1>(0, 3), center(0, 0.8, 0.7);
  const double t = std::tan(25 * kPi / 180);
  int red = 0, blue = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const Vec3 d = (inv.block<3, 3>(0, 0) *
                      Vec3((2 * (x + 0.5) / 96 - 1) * t, (2 * (y + 0.5) / 96 - 1) * t, -1))
                         .normalized();
      if (d.z() >= 0) continue;
      const Vec3 p = eye + (-eye.z() / d.z()) * d;  // on the mirror plane
      if (std::abs(p.x()) > 1.9 || std::abs(p.y()) > 1.9) continue;
      // The direct view of the ball hides the mirror there: skip those pixels.
      const auto hits = [&](const Vec3& o, const Vec3& dir, double margin) {
        const Vec3 oc = o - center;
        const double b = oc.dot(dir), c = oc.squaredNorm() - 0.25;
        return b * b - c > margin && -b > 0;
      };
      if (hits(eye, d, -0.05)) continue;
      const Vec3 r(d.x(), d.y(), -d.z());
      const bool h = hits(p, r, 0.03), miss = !hits(p, r, -0.03);
      if (!h && !miss) continue;  // near the reflection's silhouette
      const Eigen::Vector4d c(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2), img.at(x, y, 3));
      if (h) {
        ++red;
        CHECK((c.head<3>() - Vec3(1, 0, 0)).norm() < 1e-6);
      } else {
        ++blue;
        CHECK((c.head<3>() - Vec3(0, 0, 1)).norm() < 1e-6);
      }
    }
  CHECK(red > 100);
  CHECK(blue > 1000);
  // A curved object cannot be a planar mirror.
  w.objects[1].material.reflection = Reflection::planar_mirror;
  CHECK_THROWS_WITH(render(w, view, perspective(50, 1, 0.1, 20), s),
                    Catch::Contains("must be flat"));
}

TEST_CASE("Progress reaches 1 once, at the end, in order", "[render][issue15]") {
  // Issue 15.7: the count was taken outside the callback's lock. With a 2 ms callback, 20 of 20
  // renders reported out of order and 4 of 20 never reported 1.0. A slow callback on 3 threads
  // makes the race all but certain without the fix.
  RenderSettings s;
  s.width = 200, s.height = 130;
  std::vector<double> seen;
  s.progress = [&](double f) {
    seen.push_back(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  };
  s.threads = 3;
  for (int run = 0; run < 5; ++run) {
    seen.clear();
    render({plane_object(nullptr, NormalMethod::none)}, translate(Vec3(0, 0, -2)),
           perspective(40, 1, 0.5, 10), {}, s);
    REQUIRE(seen.size() == 12);  // 4 × 3 tiles of 64
    for (std::size_t k = 0; k < seen.size(); ++k) CHECK(seen[k] == static_cast<double>(k + 1) / 12);
    CHECK(seen.back() == 1.0);
  }
}

TEST_CASE("A captured cube map shows the room in the reflected directions", "[render][issue15]") {
  // A mirror ball in a room of six flat-colored walls, seen from inside the room. Where the
  // ball's normal bisects the view direction and an axis, the reflection is that axis's wall.
  // Issue 15.11: the capture's clip planes were fixed at 0.05 … 100, so a room 300 units wide
  // (k = 150) or 2 cm wide (k = 0.01) reflected nothing; they now come from the scene's bounds.
  for (const double k : {1.0, 150.0, 0.01}) {
    INFO("room scale " << k);
    World w;
    const Mat4 S = Eigen::Affine3d(Eigen::Scaling(2.0 * k)).matrix();
    const Vec3 colors[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                            {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};  // +x −x +y −y +z −z
    const Mat4 models[6] = {translate(k * Vec3(1, -1, 1)) * rotate(1, 90) * S,
                            translate(k * Vec3(-1, -1, 1)) * rotate(1, 90) * S,
                            translate(k * Vec3(-1, 1, -1)) * rotate(0, 90) * S,
                            translate(k * Vec3(-1, -1, -1)) * rotate(0, 90) * S,
                            translate(k * Vec3(-1, -1, 1)) * S,
                            translate(k * Vec3(-1, -1, -1)) * S};
    for (int c = 0; c < 6; ++c) {
      RenderObject wall = plane_object(nullptr, NormalMethod::none);
      wall.model = models[c];
      wall.material.albedo = colors[c];
      w.objects.push_back(wall);
    }
    RenderObject ball;
    ball.surface = make_surface_set(R"({"type":"sphere","radius":0.3})");
    ball.model = translate(Vec3(0, 0.3 * k, 0)) * Eigen::Affine3d(Eigen::Scaling(k)).matrix();
    ball.resolution = 48;
    ball.material.reflection = Reflection::capture;
    ball.material.capture_size = 32;
    w.objects.push_back(ball);
    const Vec3 center(0, 0.3 * k, 0), eye(0, -0.8 * k, 0);
    const Mat4 view = look_at(eye, center, Vec3(0, 0, 1)),
               proj = perspective(40, 1, 0.05 * k, 10 * k);
    RenderSettings s;
    s.target = RenderTarget::float32;
    s.width = s.height = 128;
    s.ambient = 1;  // walls show their albedo
    s.cull_back = false;
    RenderStats st;
    const Image img = render(w, view, proj, s, &st);
    CHECK(st.passes_ms > 0);
    const auto pixel_of = [&](const Vec3& p) {
      const Vec4 c = proj * view * p.homogeneous();
      return std::pair<int, int>(static_cast<int>((c.x() / c.w() + 1) * 64),
                                 static_cast<int>((c.y() / c.w() + 1) * 64));
    };
    // Normals halfway between the view direction (to the eye) and an axis reflect along that axis.
    const struct {
      Vec3 axis;
      int wall;
    } cases[] = {{{0, 0, 1}, 4}, {{0, 0, -1}, 5}, {{1, 0, 0}, 0}, {{-1, 0, 0}, 1}, {{0, -1, 0}, 3}};
    for (const auto& c : cases) {
      const Vec3 v = (eye - center).normalized();
      const Vec3 n = (v + c.axis).norm() > 1e-9 ? Vec3((v + c.axis).normalized()) : v;
      const auto [x, y] = pixel_of(center + 0.3 * k * n);
      INFO("axis " << c.axis.transpose() << " pixel " << x << ", " << y);
      for (int q = 0; q < 3; ++q) CHECK(img.at(x, y, q) == Approx(colors[c.wall][q]).margin(1e-6));
    }
  }
  // The derived range: far 1 % beyond the farthest corner, near 1e-5 of it.
  const auto [near, far] = capture_clip_range(Vec3::Zero(), {{Vec3(-1, -2, -2), Vec3(1, 2, 2)}});
  CHECK(far == Approx(3.03).epsilon(1e-12));
  CHECK(near == Approx(3.03e-5).epsilon(1e-12));
}

TEST_CASE("Every (face, u, v) the renderer shades lies in its face's domain",
          "[render][issue15][slow]") {
  // Issue 15.1: interpolated parameters at a pixel on a face edge left the domain by rounding
  // and the snapped-edge coverage (cube.obj, displaced, eye (-4, -3, 2.5): (0.367, -1.4e-5) on
  // face 2). Subdivision faces refuse points outside their domain, so a render that makes one
  // throws. Many cameras around a Catmull-Clark and a Loop mesh, displaced and bump-mapped.
  const std::string data = WRINKLE_TEST_DATA;
  const DisplacementPtr bump = make_displacement(
      R"({"type":"solid","amplitude":0.05,"field":{"type":"fbm","frequency":2}})");
  int renders = 0;
  for (const auto& [mesh, scheme] :
       {std::pair{"cube.obj", "catmull-clark"}, std::pair{"octahedron.obj", "loop"}})
    for (const bool displace : {true, false}) {
      RenderObject o;
      o.surface = make_surface_set(R"({"type":"subdivision","mesh":")" + data + "/" + mesh +
                                   R"(","scheme":")" + scheme + R"("})");
      o.bump = bump;
      o.displace = displace;
      o.resolution = displace ? 64 : 8;
      RenderSettings s;
      s.width = 320, s.height = 240;  // 12 of the 48 renders threw before the fix (21 at 800 × 600)
      for (int k = 0; k < 12; ++k) {
        // Eyes on a spiral around the mesh, the issue's eye first.
        const double phi = 3.7850937623830774 + 2.399963229728653 * k, z = 2.5 - 0.45 * k;
        const Vec3 eye(5 * std::cos(phi), 5 * std::sin(phi), z);
        INFO(mesh << (displace ? " displaced" : " bumped") << ", eye " << eye.transpose());
        CHECK_NOTHROW(render({o}, look_at(eye, Vec3::Zero(), Vec3(0, 0, 1)),
                             perspective(30, 800.0 / 600, 0.5, 100), {}, s));
        ++renders;
      }
    }
  CHECK(renders == 48);
}

TEST_CASE("A mesh at resolution 1 is drawn as it is, its own vertices displaced",
          "[render][mesh][issue17]") {
  // A triangle mesh at resolution 1 goes to the rasterizer with its own vertices and triangles
  // (triangle i is face i). Displaced by a constant d along its normals (0, 0, 1), it must
  // render as the same mesh moved up by d; undisplaced, it must not.
  const auto grid = [](double z) {
    TriangleMesh m;
    const int n = 4;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        m.positions.emplace_back(-1 + 2.0 * i / n, -1 + 2.0 * j / n, z);
        m.normals.emplace_back(0, 0, 1);
        m.uvs.emplace_back(static_cast<double>(i) / n, static_cast<double>(j) / n);
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = j * (n + 1) + i;
        m.triangles.push_back({a, a + 1, a + n + 2});
        m.triangles.push_back({a, a + n + 2, a + n + 1});
      }
    return m;
  };
  const auto object = [&](double z, bool displace) {
    RenderObject o;
    o.surface = mesh_surface_set(grid(z), "grid", true);
    o.bump = make_displacement(R"({"type":"constant","value":0.25})");
    o.displace = displace;
    o.resolution = 1;
    o.material.albedo = Vec3(0.8, 0.45, 0.25);
    return o;
  };
  RenderSettings s;
  s.width = s.height = 64;
  const Mat4 view = look_at(Vec3(0.7, -2.5, 2), Vec3::Zero(), Vec3(0, 0, 1));
  const Mat4 proj = perspective(40, 1, 0.5, 20);
  const std::vector<Light> lights{{Vec3(1, 1, 3), Vec3(1, 1, 1)}};
  const Image displaced = render({object(0, true)}, view, proj, lights, s);
  const Image moved = render({object(0.25, false)}, view, proj, lights, s);
  const Image flat = render({object(0, false)}, view, proj, lights, s);
  int differ_moved = 0, differ_flat = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) {
        differ_moved += std::abs(displaced.at(x, y, c) - moved.at(x, y, c)) > 1.5 / 255;
        differ_flat += std::abs(displaced.at(x, y, c) - flat.at(x, y, c)) > 1.5 / 255;
      }
  CHECK(differ_moved == 0);
  CHECK(differ_flat > 300);
}

namespace {
// GL 4.6 §17.3.7, written out here independently of the library: linear → sRGB, then the
// 8-bit normalized conversion round(255 c).
int gl_srgb8(double l) {
  double c;
  if (!(l > 0))
    c = 0;
  else if (l < 0.0031308)
    c = 12.92 * l;
  else if (l < 1)
    c = 1.055 * std::pow(l, 0.41666) - 0.055;
  else
    c = 1;
  return static_cast<int>(std::lround(255 * c));
}
}  // namespace

TEST_CASE("sRGB stores are GL's formula to the bit, and decode-encode round trips",
          "[render][srgb][issue19]") {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> any(-0.1, 1.1), dark(0, 0.01);
  for (int i = 0; i < 1 << 20; ++i) {
    const double l = i % 4 ? any(rng) : dark(rng);
    REQUIRE(srgb_encode8(l) == gl_srgb8(l));
  }
  // Around every step of the stored byte: 128 doubles on either side of where the formula's
  // inverse puts it (the true step lies within a few ulps of that).
  for (int k = 1; k < 256; ++k) {
    const double e = (k - 0.5) / 255;
    double x = e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 1 / 0.41666);
    for (int j = 0; j < 128; ++j) x = std::nextafter(x, 0.0);
    bool stepped = false;
    for (int j = 0; j < 256; ++j, x = std::nextafter(x, 2.0)) {
      REQUIRE(srgb_encode8(x) == gl_srgb8(x));
      stepped = stepped || gl_srgb8(x) != gl_srgb8(std::nextafter(x, 2.0));
    }
    CHECK(stepped);  // the step was inside the window
  }
  CHECK(srgb_encode8(std::nan("")) == 0);
  CHECK(srgb_encode8(std::numeric_limits<double>::infinity()) == 255);
  CHECK(srgb_encode8(0.5) == 188);
  for (int k = 0; k < 256; ++k)
    CHECK(srgb_encode8(srgb_decode8(static_cast<std::uint8_t>(k))) == k);
}

TEST_CASE("An sRGB framebuffer encodes stores and the clear color, and blends in linear",
          "[render][srgb][issue19]") {
  const Mat4 view = translate(Vec3(0, 0, -2)), proj = perspective(40, 1, 0.5, 10);
  RenderSettings s;
  s.width = s.height = 32;
  s.ambient = 1;  // color = Kd exactly
  s.clear = Vec4(0.2, 0.4, 0.9, 0.6);
  s.framebuffer_srgb = true;
  RenderObject opaque = plane_object(nullptr, NormalMethod::none), glass = opaque;
  opaque.material.albedo = Vec3(0.3, 0.6, 0.05);
  opaque.model = translate(Vec3(-1.2, -0.5, 0));  // the left part of the image
  glass.material.albedo = Vec3(0.9, 0.1, 0.5);
  glass.material.opacity = 0.4;
  glass.model = translate(Vec3(0.2, -0.5, 0));  // the right part, over the clear color
  const Image img = render({opaque, glass}, view, proj, {}, s);
  const auto px = [&](int x, int y, int c) {
    return static_cast<int>(std::lround(img.at(x, y, c) * 255));
  };
  // The clear color as GL stores it: rgb encoded, alpha not.
  const std::array<int, 4> clear = {gl_srgb8(0.2), gl_srgb8(0.4), gl_srgb8(0.9), 153};
  const std::array<int, 4> solid = {gl_srgb8(0.3), gl_srgb8(0.6), gl_srgb8(0.05), 255};
  // Over the clear color, in linear: the destination decoded from its stored bytes.
  std::array<int, 4> over{};
  for (int c = 0; c < 3; ++c) {
    const double d = srgb_decode8(static_cast<std::uint8_t>(clear[static_cast<std::size_t>(c)]));
    over[static_cast<std::size_t>(c)] = gl_srgb8(0.4 * glass.material.albedo[c] + 0.6 * d);
  }
  over[3] = static_cast<int>(std::lround(255 * (0.4 * 0.4 + 0.6 * (153 / 255.0))));
  int n_clear = 0, n_solid = 0, n_over = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const std::array<int, 4> p = {px(x, y, 0), px(x, y, 1), px(x, y, 2), px(x, y, 3)};
      if (p == clear)
        ++n_clear;
      else if (p == solid)
        ++n_solid;
      else if (p == over)
        ++n_over;
      else
        FAIL("pixel (" << x << ", " << y << ") is none of the three: " << p[0] << " " << p[1] << " "
                       << p[2]);
    }
  CHECK(n_clear > 50);
  CHECK(n_solid > 50);
  CHECK(n_over > 50);
  // Blending the stored (encoded) bytes instead would give other values.
  CHECK(std::lround(0.4 * gl_srgb8(0.9) + 0.6 * clear[0]) != over[0]);
}
