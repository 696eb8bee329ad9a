#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "test_common.hpp"
#include "wrinkle/raster/blend.hpp"

using namespace wrinkle;

namespace {

// The GL model written out separately from src/raster/blend.cpp: unorm factors k/255, each
// product rounded as GL implementations do, ⌊(t + ⌊t/256⌋ + 128) / 256⌋ for t = a·b (the
// next test pins how that differs from exact rounding), saturating sums and differences.
Rgba8 reference(const BlendState& st, const Rgba8& s8, const Rgba8& d8) {
  double s[4], d[4], k[4];
  for (int c = 0; c < 4; ++c) {
    s[c] = s8[static_cast<std::size_t>(c)], d[c] = d8[static_cast<std::size_t>(c)];
    k[c] = std::round(std::clamp(st.constant[c], 0.0, 1.0) * 255);
  }
  const auto F = [&](BlendFactor f, int c) -> double {
    switch (f) {
      case BlendFactor::zero:
        return 0;
      case BlendFactor::one:
        return 255;
      case BlendFactor::src_color:
        return s[c];
      case BlendFactor::one_minus_src_color:
        return 255 - s[c];
      case BlendFactor::dst_color:
        return d[c];
      case BlendFactor::one_minus_dst_color:
        return 255 - d[c];
      case BlendFactor::src_alpha:
        return s[3];
      case BlendFactor::one_minus_src_alpha:
        return 255 - s[3];
      case BlendFactor::dst_alpha:
        return d[3];
      case BlendFactor::one_minus_dst_alpha:
        return 255 - d[3];
      case BlendFactor::constant_color:
        return k[c];
      case BlendFactor::one_minus_constant_color:
        return 255 - k[c];
      case BlendFactor::constant_alpha:
        return k[3];
      case BlendFactor::one_minus_constant_alpha:
        return 255 - k[3];
      case BlendFactor::src_alpha_saturate:
        return c == 3 ? 255 : std::min(s[3], 255 - d[3]);
    }
    return 0;
  };
  Rgba8 r;
  for (int c = 0; c < 4; ++c) {
    const BlendEquation eq = c == 3 ? st.equation_alpha : st.equation_rgb;
    const auto gl_round = [](double t) {
      return std::floor((t + std::floor(t / 256) + 128) / 256);
    };
    const double x = gl_round(s[c] * F(c == 3 ? st.src_alpha : st.src_rgb, c));
    const double y = gl_round(d[c] * F(c == 3 ? st.dst_alpha : st.dst_rgb, c));
    double v = 0;
    switch (eq) {
      case BlendEquation::add:
        v = std::min(255.0, x + y);
        break;
      case BlendEquation::subtract:
        v = std::max(0.0, x - y);
        break;
      case BlendEquation::reverse_subtract:
        v = std::max(0.0, y - x);
        break;
      case BlendEquation::min:
        v = std::min(s[c], d[c]);
        break;
      case BlendEquation::max:
        v = std::max(s[c], d[c]);
        break;
    }
    r[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(v);
  }
  return r;
}

}  // namespace

TEST_CASE("8-bit blending equals the GL model for every factor and equation", "[blend]") {
  const int values[] = {0, 1, 2, 63, 64, 127, 128, 129, 191, 254, 255};
  long long checked = 0;
  for (int fs = 0; fs < 15; ++fs)
    for (int fd = 0; fd < 15; ++fd)
      for (int eq = 0; eq < 5; ++eq) {
        BlendState st;
        st.src_rgb = static_cast<BlendFactor>(fs);
        st.src_alpha = static_cast<BlendFactor>((fs + 4) % 15);  // separate alpha factors too
        st.dst_rgb = static_cast<BlendFactor>(fd);
        st.dst_alpha = static_cast<BlendFactor>((fd + 7) % 15);
        st.equation_rgb = static_cast<BlendEquation>(eq);
        st.equation_alpha = static_cast<BlendEquation>((eq + 2) % 5);
        st.constant = Eigen::Vector4d(0.2, 0.5, 0.9, 0.35);
        for (int a : values)
          for (int b : values) {
            const Rgba8 s = {static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(b),
                             static_cast<std::uint8_t>(255 - a), static_cast<std::uint8_t>(b)};
            const Rgba8 d = {static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(a),
                             static_cast<std::uint8_t>(a / 2), static_cast<std::uint8_t>(255 - a)};
            if (blend8(st, s, d) != reference(st, s, d))
              FAIL(to_string(st.src_rgb) << "," << to_string(st.dst_rgb) << " "
                                         << to_string(st.equation_rgb) << " at " << a << "," << b);
            ++checked;
          }
      }
  CHECK(checked == 15LL * 15 * 5 * 121);
}

TEST_CASE("GL's 8-bit product is round(a·b/255) but for 24 pairs, where it is one lower",
          "[blend]") {
  BlendState st;
  st.src_rgb = st.src_alpha = BlendFactor::dst_color;
  int lower = 0;
  for (int a = 0; a < 256; ++a)
    for (int b = 0; b < 256; ++b) {
      const Rgba8 r = blend8(st, {static_cast<std::uint8_t>(a), 0, 0, 0},
                             {static_cast<std::uint8_t>(b), 0, 0, 0});
      const long exact = std::lround(a * b / 255.0);
      REQUIRE((r[0] == exact || r[0] == exact - 1));
      lower += r[0] != exact;
    }
  CHECK(lower == 24);  // e.g. 152·229 = 34808: 136.502 rounds to 137, GL gives 136
}

TEST_CASE("Float blending is the formula, unclamped", "[blend]") {
  BlendState st;
  st.src_rgb = BlendFactor::src_alpha;
  st.dst_rgb = BlendFactor::one_minus_src_alpha;
  const Eigen::Vector4d s(1, 0, 0.5, 0.25), d(0, 0, 1, 1);
  const Eigen::Vector4d r = blend(st, s, d);
  CHECK(r[0] == 0.25);
  CHECK(r[2] == 0.125 + 0.75);
  CHECK(r[3] == 0.25);  // alpha: ONE, ZERO
  st.src_rgb = st.dst_rgb = BlendFactor::one;
  CHECK(blend(st, Eigen::Vector4d(0.8, 0, 0, 0), Eigen::Vector4d(0.7, 0, 0, 0))[0] ==
        Approx(1.5));  // no clamp
  st.equation_rgb = BlendEquation::reverse_subtract;
  CHECK(blend(st, Eigen::Vector4d(0.8, 0, 0, 0), Eigen::Vector4d(0.5, 0, 0, 0))[0] == Approx(-0.3));
  st.equation_rgb = BlendEquation::min;
  st.src_rgb = BlendFactor::zero;  // ignored by MIN
  CHECK(blend(st, Eigen::Vector4d(0.8, 0, 0, 0), Eigen::Vector4d(0.5, 0, 0, 0))[0] == 0.5);
}

TEST_CASE("Blend names parse as in GL", "[blend]") {
  CHECK(parse_blend_factor("ONE_MINUS_SRC_ALPHA") == BlendFactor::one_minus_src_alpha);
  CHECK(parse_blend_factor("gl_src_alpha_saturate") == BlendFactor::src_alpha_saturate);
  CHECK(parse_blend_equation("REVERSE_SUBTRACT") == BlendEquation::reverse_subtract);
  CHECK_THROWS_WITH(parse_blend_factor("HALF"), Catch::Contains("unknown blend factor 'HALF'"));
  CHECK_THROWS_WITH(parse_blend_equation("AVG"), Catch::Contains("unknown blend equation"));
}

TEST_CASE("Image blending: n images, each weighted 1/n", "[blend]") {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> B(0, 255);
  std::uniform_real_distribution<double> U(0, 1);
  for (std::size_t n : {2u, 3u, 4u, 5u, 7u, 15u}) {
    // Float: the mean, exactly as summed in double.
    std::vector<Eigen::Vector4d> f(n);
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (auto& x : f) x = Eigen::Vector4d(U(rng), U(rng), U(rng), U(rng)), sum += x;
    CHECK((blend_average(f) - sum / static_cast<double>(n)).norm() == 0);
    // 8-bit: the GL sequence d ← CONSTANT_ALPHA · s + ONE · d, with the constant 1/n in 8 bits.
    BlendState st;
    st.src_rgb = st.src_alpha = BlendFactor::constant_alpha;
    st.dst_rgb = st.dst_alpha = BlendFactor::one;
    st.constant = Eigen::Vector4d(0, 0, 0, 1.0 / static_cast<double>(n));
    const int k =
        static_cast<int>(std::lround(255.0 / static_cast<double>(n)));  // the 8-bit constant
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<Rgba8> s(n);
      for (auto& x : s)
        for (auto& c : x) c = static_cast<std::uint8_t>(B(rng));
      Rgba8 d = {0, 0, 0, 0};
      for (const Rgba8& x : s) d = blend8(st, x, d);
      CHECK(blend_average8(s) == d);
      // Each term is round(s k / 255), so the result is Σ round(s k/255), saturated at 255.
      for (std::size_t c = 0; c < 4; ++c) {
        int acc = 0;
        for (const Rgba8& x : s) {
          const int t = x[c] * k;
          acc = std::min(255, acc + ((t + (t >> 8) + 0x80) >> 8));
        }
        CHECK(static_cast<int>(d[c]) == acc);
        // When n divides 255 the constant is exact and the mean is off by at most n/2 steps of rounding.
        if (255 % n == 0) {
          double mean = 0;
          for (const Rgba8& x : s) mean += x[c] / static_cast<double>(n);
          CHECK(std::abs(d[c] - mean) <= 0.5 * static_cast<double>(n) + 1e-9);
        }
      }
    }
  }
  CHECK_THROWS(blend_average8({}));
}

TEST_CASE("Blend-state strings: two or four factors, one or two equations", "[blend]") {
  BlendState st;
  parse_blend_func("src_alpha,ONE_MINUS_SRC_ALPHA", st);
  CHECK(st.src_rgb == BlendFactor::src_alpha);
  CHECK(st.src_alpha == BlendFactor::src_alpha);
  CHECK(st.dst_alpha == BlendFactor::one_minus_src_alpha);
  parse_blend_func("ONE,ZERO,CONSTANT_ALPHA,ONE", st);
  CHECK(st.src_rgb == BlendFactor::one);
  CHECK(st.dst_rgb == BlendFactor::zero);
  CHECK(st.src_alpha == BlendFactor::constant_alpha);
  CHECK(st.dst_alpha == BlendFactor::one);
  parse_blend_equations("REVERSE_SUBTRACT,max", st);
  CHECK(st.equation_rgb == BlendEquation::reverse_subtract);
  CHECK(st.equation_alpha == BlendEquation::max);
  parse_blend_equations("MIN", st);
  CHECK(st.equation_alpha == BlendEquation::min);
  CHECK_THROWS_WITH(parse_blend_func("ONE,ZERO,ONE", st), Catch::Contains("got 'ONE,ZERO,ONE'"));
  CHECK_THROWS_WITH(parse_blend_func("ONE,HALF", st), Catch::Contains("'HALF'"));
  CHECK_THROWS_WITH(parse_blend_equations("ADD,ADD,ADD", st),
                    Catch::Contains("expected EQ or EQ,EQ_ALPHA"));
}
