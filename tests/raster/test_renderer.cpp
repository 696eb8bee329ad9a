#include <catch2/catch.hpp>

#include <cmath>

#include "test_common.hpp"
#include "wrinkle/raster/renderer.hpp"

using namespace wrinkle;

namespace {

RenderObject plane_object(const DisplacementPtr& bump, NormalMethod method) {
  RenderObject o;
  o.surface = make_surface_set(R"({"type":"plane"})");
  o.bump = bump;
  o.material.albedo = Vec3(0.8, 0.45, 0.25);
  o.material.bump_method = method;
  o.model = translate(Vec3(-0.5, -0.5, 0));  // the unit square centred on the axis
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
  const Light tilted{Vec3(0, std::sin(60 * kPi / 180), std::cos(60 * kPi / 180)), Vec3(1, 1, 1), true};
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
        for (int c = 0; c < 3; ++c) sum += std::abs(static_cast<double>(a.at(x, y, c)) - b.at(x, y, c));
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
  s.ambient = 1;  // colour = Kd: identifies the object
  RenderObject near_plane = plane_object(nullptr, NormalMethod::none), far_plane = near_plane;
  near_plane.material.albedo = Vec3(1, 0, 0);
  far_plane.material.albedo = Vec3(0, 0, 1);
  Mat4 scale = Mat4::Identity();
  scale(0, 0) = scale(1, 1) = 2;
  far_plane.model = translate(Vec3(-1, -1, -1)) * scale;  // twice as large, and behind
  for (const auto& order : {std::vector<RenderObject>{near_plane, far_plane}, std::vector<RenderObject>{far_plane, near_plane}}) {
    const Image img = render(order, view, proj, {}, s);
    CHECK(img.at(16, 16, 0) == 1.0f);  // centre: the near plane, whatever the drawing order
    CHECK(img.at(16, 16, 2) == 0.0f);
  }
}
