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

Image draw(const AAScene& sc, double shininess, SpecularAA aa, int size, int supersample,
           double variance = 1) {
  World w = sc.world;
  w.objects[0].material.shininess = shininess;
  w.objects[0].material.specular_aa_variance = variance;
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

TEST_CASE("Specular AA: footprint beats none and toksvig against the reference",
          "[render][aa][slow]") {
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

TEST_CASE("Specular AA: a slow orbit flickers as little as the reference",
          "[render][aa][slow][orbit]") {
  // 30 frames, the torus turning 0.3° a frame; per pixel the standard deviation of the
  // frame-to-frame differences, averaged over the pixels covered in every frame.
  const AAScene sc = scenes()[0];
  const int size = 64, frames = 30;
  const auto flicker = [&](SpecularAA aa, int supersample) {
    std::vector<Image> f;
    for (int t = 0; t < frames; ++t) {
      AAScene s = sc;
      s.world.objects[0].model = rotate(2, 0.3 * t) * sc.world.objects[0].model;
      f.push_back(draw(s, 256, aa, size, supersample));
    }
    double sum = 0;
    long count = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        bool covered = true;
        for (const Image& im : f) covered = covered && im.at(x, y, 3) >= 1.0f;
        if (!covered) continue;
        for (int c = 0; c < 3; ++c) {
          double m = 0, m2 = 0;
          for (int t = 0; t + 1 < frames; ++t) {
            const double d = double(f[static_cast<std::size_t>(t + 1)].at(x, y, c)) -
                             double(f[static_cast<std::size_t>(t)].at(x, y, c));
            m += d, m2 += d * d;
          }
          m /= frames - 1, m2 /= frames - 1;
          sum += std::sqrt(std::max(0.0, m2 - m * m));
        }
        ++count;
      }
    return sum / (3.0 * static_cast<double>(count));
  };
  const double ref = flicker(SpecularAA::none, 16), none = flicker(SpecularAA::none, 1),
               fp = flicker(SpecularAA::footprint, 1), tok = flicker(SpecularAA::toksvig, 1);
  std::printf("orbit flicker: reference %.5f  none %.5f  toksvig %.5f  footprint %.5f (%.2fx)\n",
              ref, none, tok, fp, fp / ref);
  CHECK(fp <= 1.2 * ref);
  CHECK(fp >= ref / 1.2);   // and not blurred still: toksvig's wider lobes flicker less
  CHECK(none > 1.2 * ref);  // what the filter removes: the unfiltered lobe flickers
}

TEST_CASE("Specular AA: the derived variance, not the engines' smaller constants, fits best",
          "[render][aa][slow]") {
  // The footprint's covariance times c: c = 1 is Filament's 2/κ on α² (σ² = 1/κ per axis for a
  // von Mises-Fisher lobe of concentration κ); Unity's 0.5/κ is c = 0.25. Summed RMSE over the
  // three scenes at shininess 256.
  const int size = 96;
  std::vector<Image> refs;
  for (const AAScene& sc : scenes()) refs.push_back(draw(sc, 256, SpecularAA::none, size, 16));
  const auto error = [&](double c) {
    double e = 0;
    int i = 0;
    for (const AAScene& sc : scenes())
      e += rmse(draw(sc, 256, SpecularAA::footprint, size, 1, c),
                refs[static_cast<std::size_t>(i++)]);
    return e;
  };
  const double e25 = error(0.25), e50 = error(0.5), e100 = error(1), e200 = error(2);
  std::printf("variance scale 0.25 %.5f  0.5 %.5f  1 %.5f  2 %.5f\n", e25, e50, e100, e200);
  CHECK(e100 < e25);
  CHECK(e100 < e50);
  CHECK(e100 < e200);
}
