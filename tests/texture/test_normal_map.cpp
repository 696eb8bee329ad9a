#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>
#include <unistd.h>

#include "test_common.hpp"

using namespace wrinkle;

namespace {
std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("wrinkle_nm_" + std::to_string(::getpid()) + "_" + name))
      .string();
}
}  // namespace

TEST_CASE("Bake then decode reproduces the first-order normal within quantization",
          "[normal_map]") {
  const SurfacePtr sphere = std::make_shared<Sphere>(1.0);
  const auto bump = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":4,"fv":3})");
  BakeOptions o;
  o.width = o.height = 48;
  const Image map = bake_normal_map(*sphere, bump, o);
  for (int bits : {8, 16}) {
    const std::string path = temp("bake.png");
    write_png(path, map, bits);
    const NormalMapDisplacement decoded(read_image(path), NormalMapConvention::opengl, Wrap::repeat,
                                        sphere);
    std::remove(path.c_str());
    double worst = 0;
    for (int j = 4; j < 44; ++j)  // away from the poles, where T = normalize(p_u) is undefined
      for (int i = 0; i < 48; ++i) {
        const double u = (i + 0.5) / 48, v = (j + 0.5) / 48;
        const Vec3 want = displaced_normal(*sphere, *bump, u, v, NormalMethod::first_order);
        const Vec3 got = displaced_normal(*sphere, decoded, u, v, NormalMethod::first_order);
        worst = std::max(worst, (want - got).cwiseAbs().maxCoeff());
        // With d = 0 the exact and first-order normals of a decoded map coincide.
        CHECK(angle_between(got, displaced_normal(*sphere, decoded, u, v, NormalMethod::exact)) <
              1e-14);
      }
    INFO(bits << " bits: worst component error " << worst);
    CHECK(worst <= (bits == 8 ? 1 / 127.5 : 1e-4));
    CHECK(worst > 0);  // quantization is real
  }
}

TEST_CASE("OpenGL and DirectX maps differ exactly in green, a flat bump bakes to (128, 128, 255)",
          "[normal_map]") {
  const Torus torus(1, 0.4);
  const auto bump =
      make_displacement(R"({"type":"gaussian","amplitude":0.05,"u0":0.5,"v0":0.5,"sigma":0.2})");
  BakeOptions o;
  o.width = o.height = 32;
  const std::string gl_path = temp("gl.png"), dx_path = temp("dx.png");
  write_png(gl_path, bake_normal_map(torus, bump, o));
  o.convention = NormalMapConvention::directx;
  write_png(dx_path, bake_normal_map(torus, bump, o));
  const Image gl = read_image(gl_path), dx = read_image(dx_path);
  int green_differs = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      CHECK(gl.at(x, y, 0) == dx.at(x, y, 0));
      CHECK(gl.at(x, y, 2) == dx.at(x, y, 2));
      const long g = std::lround(gl.at(x, y, 1) * 255), d = std::lround(dx.at(x, y, 1) * 255);
      CHECK((g + d == 255 || (g == 128 && d == 128)));
      green_differs += g != d;
    }
  CHECK(green_differs > 500);
  o.convention = NormalMapConvention::opengl;
  const std::string flat_path = temp("flat.png");
  write_png(flat_path, bake_normal_map(torus, make_displacement(R"({"type":"none"})"), o));
  const Image flat = read_image(flat_path);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      CHECK(std::lround(flat.at(x, y, 0) * 255) == 128);
      CHECK(std::lround(flat.at(x, y, 1) * 255) == 128);
      CHECK(std::lround(flat.at(x, y, 2) * 255) == 255);
    }
  for (const std::string& p : {gl_path, dx_path, flat_path}) std::remove(p.c_str());
}

TEST_CASE("The normal_map bump spec binds to each face and refuses bad maps",
          "[normal_map][spec]") {
  Image gray(4, 4, 1);
  const std::string path = temp("gray.png");
  write_png(path, gray);
  CHECK_THROWS_WITH(make_displacement(R"({"type":"normal_map","path":")" + path + R"("})"),
                    Catch::Contains("3 channels"));
  Image flat(4, 4, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) flat.at(x, y, 0) = flat.at(x, y, 1) = 0.5f, flat.at(x, y, 2) = 1.0f;
  write_png(path, flat, 16);
  const auto b =
      make_displacement(R"({"type":"normal_map","path":")" + path + R"(","convention":"directx"})");
  const SurfaceSet set =
      make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  std::vector<Vec3> n(1), base(1);
  const std::vector<double> u = {0.3}, v = {0.6};
  displace_batch(set, b, {}, u, v, NormalMethod::exact, {}, n);
  displace_batch(set, b, {}, u, v, NormalMethod::none, {}, base);
  CHECK(angle_between(n[0], base[0]) < 1e-4);  // a flat map leaves the normal alone (16-bit 0.5)
  std::remove(path.c_str());
}

TEST_CASE("Bake, decode and height maps share one texture convention on any domain",
          "[normal_map][height_map][issue15]") {
  // Issue 15.12: bake (and the renderer) used domain-normalized (u, v), the height-map and
  // normal-map lookups raw (u, v), so bake → decode broke on a domain other than [0, 1]².
  // A formula surface over [0, 2π] × [−1, 1] (an elliptic cylinder).
  const SurfacePtr s = make_formula_surface(
      [](auto u, auto v) {
        using std::cos, std::sin;
        return std::array{1.5 * cos(u), sin(u), 0.8 * v};
      },
      Domain{0, 2 * kPi, -1, 1});
  const auto bump = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":0.5,"fv":1})");
  BakeOptions o;
  o.width = 64, o.height = 32;
  const std::string path = temp("domain.png");
  write_png(path, bake_normal_map(*s, bump, o), 16);
  const DisplacementPtr decoded =
      wrinkle::bind(make_displacement(R"({"type":"normal_map","path":")" + path + R"("})"), s);
  std::remove(path.c_str());
  double worst = 0;
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 64; ++i) {  // texel centers: bilinear lookups return the texel itself
      const double u = 2 * kPi * (i + 0.5) / 64, v = -1 + 2 * (j + 0.5) / 32;
      const Vec3 want = displaced_normal(*s, *bump, u, v, NormalMethod::first_order);
      worst = std::max(worst, angle_between(want, displaced_normal(*s, *decoded, u, v,
                                                                   NormalMethod::first_order)));
    }
  INFO("worst angle " << worst);
  CHECK(worst < 2e-4);  // 16-bit quantization: ≤ 1/65535 per component
  // A height map bound to the surface covers its whole domain: d at (u0 + s Δu, v0 + t Δv)
  // is the unbound map's d at (s, t), its derivatives divided by Δu and Δv.
  Image h(8, 4, 1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) h.at(x, y, 0) = static_cast<float>(std::sin(x + 2.0 * y));
  const DisplacementPtr plain = std::make_shared<HeightMap>(h, 0.1);
  const DisplacementPtr on_s = wrinkle::bind(plain, s);
  REQUIRE(on_s != plain);
  CHECK(wrinkle::bind(plain, std::make_shared<Sphere>(1.0)) == plain);  // [0, 1]²: as is
  for (const Vec2& st : test::random_points(50, 3)) {
    const BumpSample a = plain->eval(st.x(), st.y());
    const BumpSample b = on_s->eval(2 * kPi * st.x(), -1 + 2 * st.y());
    CHECK(b.d == Approx(a.d).margin(1e-14));
    CHECK(b.d_u == Approx(a.d_u / (2 * kPi)).margin(1e-12));
    CHECK(b.d_v == Approx(a.d_v / 2).margin(1e-12));
  }
}
