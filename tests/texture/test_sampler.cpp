#include <cmath>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

TEST_CASE("Bilinear sampling of a linear ramp is exact", "[sampler]") {
  // value(i) = 2 i + 1 at texel centers: between centers bilinear reproduces the line.
  Image ramp(16, 8, 1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) ramp.at(x, y, 0) = static_cast<float>(2 * x + 3 * y + 1);
  const Texture tex(ramp);
  SamplerOptions o;
  o.wrap_s = o.wrap_t = Wrap::clamp_to_edge;
  // Between the outermost texel centers (beyond them clamp-to-edge holds the edge value).
  for (const Vec2& q : test::random_points(200, 51, 0, 1)) {
    const double s = 0.5 / 16 + q.x() * (1 - 1.0 / 16), t = 0.5 / 8 + q.y() * (1 - 1.0 / 8);
    const double x = s * 16 - 0.5, y = t * 8 - 0.5;
    CHECK(tex.sample(s, t, o)[0] == Approx(2 * x + 3 * y + 1).epsilon(1e-14));
  }
}

TEST_CASE("Every mip level of a constant image is constant, sizes halve", "[sampler]") {
  Image c(37, 12, 3);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 37; ++x)
      for (int k = 0; k < 3; ++k) c.at(x, y, k) = 0.3f + 0.2f * static_cast<float>(k);
  const Texture tex(c);
  CHECK(tex.levels() == 6);  // 37 → 18 → 9 → 4 → 2 → 1
  CHECK(tex.level(1).width() == 18);
  CHECK(tex.level(1).height() == 6);
  for (int l = 0; l < tex.levels(); ++l)
    for (int y = 0; y < tex.level(l).height(); ++y)
      for (int x = 0; x < tex.level(l).width(); ++x)
        for (int k = 0; k < 3; ++k) CHECK(tex.level(l).at(x, y, k) == c.at(0, 0, k));
}

TEST_CASE("The level of detail for a footprint of 2^k texels is k", "[sampler]") {
  const Texture tex(Image(256, 128, 1));
  for (int k = 0; k <= 8; ++k) {
    const double texels = std::ldexp(1.0, k);
    CHECK(tex.lod(Vec2(texels / 256, 0), Vec2(0, texels / 128)) == Approx(k).margin(1e-12));
    CHECK(tex.lod(Vec2(0, texels / 128 * 0.5), Vec2(texels / 256, 0)) == Approx(k).margin(1e-12));
  }
}

TEST_CASE("Wrap modes at and beyond the edges match their definitions", "[sampler]") {
  const int n = 5;
  for (int i = -12; i <= 12; ++i) {
    CHECK(wrap_index(i, n, Wrap::repeat) == ((i % n) + n) % n);
    CHECK(wrap_index(i, n, Wrap::clamp_to_edge) == std::clamp(i, 0, n - 1));
    // Mirrored repeat reflects at every multiple of n: … 1 0 | 0 1 2 3 4 | 4 3 2 1 0 | 0 1 …
    const int period = ((i % (2 * n)) + 2 * n) % (2 * n);
    CHECK(wrap_index(i, n, Wrap::mirrored_repeat) == (period < n ? period : 2 * n - 1 - period));
  }
  Image img(4, 1, 1);
  for (int x = 0; x < 4; ++x) img.at(x, 0, 0) = static_cast<float>(x);
  const Texture tex(img);
  SamplerOptions o;
  o.filter = Filter::nearest;
  CHECK(tex.sample(1.1, 0.5, o)[0] == 0);  // repeat: texel 4 → 0
  o.wrap_s = Wrap::clamp_to_edge;
  CHECK(tex.sample(1.1, 0.5, o)[0] == 3);
  o.wrap_s = Wrap::mirrored_repeat;
  CHECK(tex.sample(1.1, 0.5, o)[0] == 3);   // texel 4 mirrors to 3
  CHECK(tex.sample(-0.1, 0.5, o)[0] == 0);  // texel −1 mirrors to 0
}

TEST_CASE("Trilinear blends adjacent levels", "[sampler]") {
  Image img(8, 8, 1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      img.at(x, y, 0) = static_cast<float>((x + y) % 2);  // checker: level 1 is 0.5
  const Texture tex(img);
  SamplerOptions o;
  o.filter = Filter::trilinear;
  const double a = tex.sample(0.5 / 8, 0.5 / 8, o, 0)[0], b = tex.sample(0.5 / 8, 0.5 / 8, o, 1)[0];
  CHECK(a == 0);
  CHECK(b == Approx(0.5));
  CHECK(tex.sample(0.5 / 8, 0.5 / 8, o, 0.25)[0] == Approx(0.75 * a + 0.25 * b));
}
