// Specular anti-aliasing (issue 19, point 5): "none", "toksvig" and "footprint" at one sample per
// pixel against the 16 × 16 supersampled reference, on three scenes at three shininesses.
#include <cmath>
#include <cstdio>

#include <catch2/catch.hpp>

#include "test_common.hpp"
#include "wrinkle/raster/renderer.hpp"
#include "wrinkle/scene/scene.hpp"

using namespace wrinkle;

namespace {

struct AAScene {
  const char* name;
  World world;
  Mat4 view, proj;
};

// A high-frequency waves torus, a noise-bumped sphere under a glossy light, a normal-mapped
// plane at grazing view.
std::vector<AAScene> scenes() {
  std::vector<AAScene> out;
  {
    AAScene s{"waves torus", {}, translate(Vec3(0, 0, -3.4)), perspective(40, 1, 0.5, 10)};
    RenderObject o;
    o.surface = make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
    o.bump = make_displacement(R"({"type":"waves","amplitude":0.0045,"fu":80,"fv":32})");
    o.model = rotate(0, -55) * rotate(2, 20);
    o.resolution = 128, o.resolution_v = 48;
    s.world.objects = {o};
    s.world.lights = {{Vec3(2, 3, 3), Vec3(1, 1, 1), false}};
    out.push_back(s);
  }
  {
    AAScene s{"noise sphere", {}, translate(Vec3(0, 0, -2.6)), perspective(40, 1, 0.5, 10)};
    RenderObject o;
    o.surface = make_surface_set(R"({"type":"sphere","radius":1})");
    o.bump = make_displacement(
        R"({"type":"noise","amplitude":0.03,"frequency":24,"octaves":4,"seed":7})");
    o.model = rotate(0, -70);
    o.resolution = 64;
    s.world.objects = {o};
    s.world.lights = {{Vec3(-1, 1.5, 2), Vec3(1, 1, 1), false}};
    out.push_back(s);
  }
  {
    AAScene s{"normal-mapped plane", {}, Mat4::Identity(), perspective(40, 1, 0.05, 20)};
    const SurfacePtr plane = make_surface(R"({"type":"plane"})");
    BakeOptions bo;
    bo.width = bo.height = 512;
    const Image map = bake_normal_map(
        *plane,
        make_displacement(
            R"({"type":"noise","amplitude":0.004,"frequency":64,"octaves":2,"seed":3})"),
        bo);
    RenderObject o;
    o.surface = single_face(plane);
    o.bump = std::make_shared<NormalMapDisplacement>(map, NormalMapConvention::opengl, Wrap::repeat,
                                                     plane);
    o.model = translate(Vec3(-2, -2, 0)) * Eigen::Affine3d(Eigen::Scaling(4.0)).matrix();
    o.resolution = 1;
    s.world.objects = {o};
    // Grazing: 80° from the plane's normal at the image center, the plane filling the view.
    s.view = look_at(Vec3(0, -1.9, 0.35), Vec3(0, 0.2, 0), Vec3(0, 0, 1));
    s.world.lights = {{Vec3(0, 0.3, -1).normalized(), Vec3(1, 1, 1), true}};
    out.push_back(s);
  }
  for (AAScene& s : out) {
    Material& m = s.world.objects[0].material;
    m.albedo = Vec3(0.25, 0.25, 0.25);
    m.specular = 0.5;
    m.bump_method = NormalMethod::exact;
  }
  return out;
}

Image draw(const AAScene& sc, double shininess, SpecularAA aa, int size, int supersample) {
  World w = sc.world;
  w.objects[0].material.shininess = shininess;
  w.objects[0].material.specular_aa = aa;
  RenderSettings st;
  st.width = st.height = size;
  st.target = RenderTarget::float32;
  st.clear = Vec4(0, 0, 0, 0);
  st.supersample = supersample;
  return render(w, sc.view, sc.proj, st);
}

// RGB RMSE over the pixels the reference covers fully (silhouettes are MSAA's business).
double rmse(const Image& a, const Image& ref) {
  double e = 0;
  long n = 0;
  for (int y = 0; y < ref.height(); ++y)
    for (int x = 0; x < ref.width(); ++x) {
      if (ref.at(x, y, 3) < 1.0f) continue;
      for (int c = 0; c < 3; ++c) {
        const double d = double(a.at(x, y, c)) - double(ref.at(x, y, c));
        e += d * d;
      }
      ++n;
    }
  return std::sqrt(e / (3.0 * static_cast<double>(std::max(n, 1L))));
}

}  // namespace

TEST_CASE("Specular AA: footprint beats none and toksvig against the reference", "[render][aa]") {
  const int size = 96;
  for (const AAScene& sc : scenes())
    for (const double s : {64.0, 256.0, 1024.0}) {
      const Image ref = draw(sc, s, SpecularAA::none, size, 16);
      const double none = rmse(draw(sc, s, SpecularAA::none, size, 1), ref),
                   tok = rmse(draw(sc, s, SpecularAA::toksvig, size, 1), ref),
                   fp = rmse(draw(sc, s, SpecularAA::footprint, size, 1), ref);
      std::printf("%-20s s=%5.0f  none %.5f  toksvig %.5f  footprint %.5f  (%.2f, %.2f)\n", sc.name,
                  s, none, tok, fp, fp / none, fp / tok);
      INFO(sc.name << " at shininess " << s << ": none " << none << ", toksvig " << tok
                   << ", footprint " << fp);
      CHECK(fp <= 0.5 * none);
      CHECK(fp <= 0.8 * tok);
    }
}
