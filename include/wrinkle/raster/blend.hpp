// wrinkle/raster/blend.hpp — OpenGL blending (glBlendFuncSeparate, glBlendEquationSeparate).
//
//   result = eq(F_s ⊙ s, F_d ⊙ d)   per channel; RGB and alpha with their own factors/equations
//   ADD x + y, SUBTRACT x − y, REVERSE_SUBTRACT y − x; MIN and MAX take min(s, d), max(s, d)
//   and ignore the factors (GL 4.6 §17.3.6).
// Factors (GL table 17.2): ZERO, ONE, SRC_COLOR, ONE_MINUS_SRC_COLOR, DST_COLOR,
// ONE_MINUS_DST_COLOR, SRC_ALPHA, ONE_MINUS_SRC_ALPHA, DST_ALPHA, ONE_MINUS_DST_ALPHA,
// CONSTANT_COLOR, ONE_MINUS_CONSTANT_COLOR, CONSTANT_ALPHA, ONE_MINUS_CONSTANT_ALPHA,
// SRC_ALPHA_SATURATE (min(A_s, 1 − A_d) for RGB, 1 for alpha).
//
// Float targets: the formula in double, unclamped (as GL does for float buffers).
// RGBA8 targets: GL's 8-bit fixed point — factors are 8-bit unorm (1 − x = 255 − x, the constant
// color rounded to 8 bits), each product rounded as (t + (t >> 8) + 0x80) >> 8 with t = a·b
// (= round(a·b / 255)), then a saturating add or subtract.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "wrinkle/core/names.hpp"
#include "wrinkle/core/threads.hpp"
#include "wrinkle/texture/image.hpp"

namespace wrinkle {
inline namespace raster {

enum class BlendFactor {
  zero,
  one,
  src_color,
  one_minus_src_color,
  dst_color,
  one_minus_dst_color,
  src_alpha,
  one_minus_src_alpha,
  dst_alpha,
  one_minus_dst_alpha,
  constant_color,
  one_minus_constant_color,
  constant_alpha,
  one_minus_constant_alpha,
  src_alpha_saturate
};
enum class BlendEquation { add, subtract, reverse_subtract, min, max };

/// GL's names without GL_ (parsing is case-insensitive).
inline constexpr NameTable<BlendFactor, 15> kBlendFactorNames{
    "blend factor",
    {{{BlendFactor::zero, "ZERO"},
      {BlendFactor::one, "ONE"},
      {BlendFactor::src_color, "SRC_COLOR"},
      {BlendFactor::one_minus_src_color, "ONE_MINUS_SRC_COLOR"},
      {BlendFactor::dst_color, "DST_COLOR"},
      {BlendFactor::one_minus_dst_color, "ONE_MINUS_DST_COLOR"},
      {BlendFactor::src_alpha, "SRC_ALPHA"},
      {BlendFactor::one_minus_src_alpha, "ONE_MINUS_SRC_ALPHA"},
      {BlendFactor::dst_alpha, "DST_ALPHA"},
      {BlendFactor::one_minus_dst_alpha, "ONE_MINUS_DST_ALPHA"},
      {BlendFactor::constant_color, "CONSTANT_COLOR"},
      {BlendFactor::one_minus_constant_color, "ONE_MINUS_CONSTANT_COLOR"},
      {BlendFactor::constant_alpha, "CONSTANT_ALPHA"},
      {BlendFactor::one_minus_constant_alpha, "ONE_MINUS_CONSTANT_ALPHA"},
      {BlendFactor::src_alpha_saturate, "SRC_ALPHA_SATURATE"}}}};
inline constexpr NameTable<BlendEquation, 5> kBlendEquationNames{
    "blend equation",
    {{{BlendEquation::add, "ADD"},
      {BlendEquation::subtract, "SUBTRACT"},
      {BlendEquation::reverse_subtract, "REVERSE_SUBTRACT"},
      {BlendEquation::min, "MIN"},
      {BlendEquation::max, "MAX"}}}};

struct BlendState {
  BlendFactor src_rgb = BlendFactor::one, dst_rgb = BlendFactor::zero;
  BlendFactor src_alpha = BlendFactor::one, dst_alpha = BlendFactor::zero;
  BlendEquation equation_rgb = BlendEquation::add, equation_alpha = BlendEquation::add;
  Eigen::Vector4d constant = Eigen::Vector4d::Zero();  ///< glBlendColor
};

using Rgba8 = std::array<std::uint8_t, 4>;

/// round(255 clamp(x, 0, 1)), ties up (NaN → 0): GL's conversion of a float to an 8-bit
/// normalized value, without the library call.
inline std::uint8_t unorm8(double x) {
  const double y = std::clamp(x, 0.0, 1.0) * 255.0;  // NaN stays NaN; the test below drops it
  if (!(y > 0)) return 0;
  const int i = static_cast<int>(y);
  return static_cast<std::uint8_t>(i + (y - i >= 0.5));
}

/// Float blending: the formula, unclamped.
Eigen::Vector4d blend(const BlendState& state, const Eigen::Vector4d& src,
                      const Eigen::Vector4d& dst);
/// RGBA8 blending with GL's 8-bit arithmetic.
Rgba8 blend8(const BlendState& state, const Rgba8& src, const Rgba8& dst);

/// GL's sRGB conversions (GL 4.6 §17.3.7 and §8.24), as an sRGB framebuffer applies them
/// (RenderSettings::framebuffer_srgb). Encoding, linear → sRGB: 0 for c ≤ 0 (and NaN), 12.92 c
/// below 0.0031308, 1.055 c^0.41666 − 0.055 below 1, else 1. Decoding: c/12.92 up to 0.04045,
/// else ((c + 0.055)/1.055)^2.4.
double gl_linear_to_srgb(double linear);
double gl_srgb_to_linear(double encoded);
/// An RGBA8 sRGB store of `linear`: round(255 gl_linear_to_srgb(linear)), to the bit, from the
/// 255 linear values where the stored byte steps (a 4096-cell table, then at most two
/// comparisons; no pow).
std::uint8_t srgb_encode8(double linear);
/// gl_srgb_to_linear(k / 255), from a table.
double srgb_decode8(std::uint8_t encoded);

/// GL names without the GL_ prefix ("ONE_MINUS_SRC_ALPHA", "REVERSE_SUBTRACT"), case-insensitive;
/// ArgumentError naming the accepted values otherwise.
BlendFactor parse_blend_factor(std::string_view name);
BlendEquation parse_blend_equation(std::string_view name);
std::string to_string(BlendFactor f);
/// Blend-state strings as the CLI and scenes write them, into `state`: "SRC,DST" or
/// "SRC,DST,SRC_ALPHA,DST_ALPHA" (glBlendFunc / glBlendFuncSeparate) and "EQ" or "EQ,EQ_ALPHA"
/// (glBlendEquation / glBlendEquationSeparate); ArgumentError naming what was wrong.
void parse_blend_func(std::string_view func, BlendState& state);
void parse_blend_equations(std::string_view equation, BlendState& state);
/// "r,g,b,a" (glBlendColor) into state.constant: four finite numbers.
void parse_blend_constant(std::string_view constant, BlendState& state);

/// Image blending, the mean of n images each weighted 1/n, as GL draws it: every image blended
/// in turn into a target cleared to 0 with glBlendColor(0, 0, 0, 1/n) and
/// glBlendFunc(CONSTANT_ALPHA, ONE), i.e. d ← (1/n) s + d.
/// Float: exactly Σ s_i / n (in double). RGBA8: GL's 8-bit arithmetic, 1/n rounded to 8 bits
/// (exact for n dividing 255; for other n the sum drifts, e.g. n = 4 weights each image 64/255).
Eigen::Vector4d blend_average(std::span<const Eigen::Vector4d> sources);
Rgba8 blend_average8(std::span<const Rgba8> sources);
std::string to_string(BlendEquation e);

/// Image-wide compositing (what `wrinkle composite` does): blend(state, src, dst) at every pixel
/// of two equal-sized images, into a 4-channel image (fewer channels read as texel() does).
/// `eight_bit`: both are quantized to 8 bits (round(255 x)) and blended with GL's 8-bit
/// arithmetic (blend8), as into an RGBA8 framebuffer; otherwise the float formula. The names
/// are used in the ArgumentError for a size mismatch. Rows on all cores (settings), the same
/// bits at any count.
Image composite(const Image& src, const Image& dst, const BlendState& state, bool eight_bit,
                std::string_view src_name = "src", std::string_view dst_name = "dst",
                const BatchSettings& settings = {});
/// The mean of two or more equal-sized images, each weighted 1/n (what `wrinkle average`
/// does): blend_average8 of the 8-bit quantized images when `eight_bit`, else blend_average.
/// `names` (one per image, or empty) are used in the ArgumentError for a size mismatch. Rows on
/// all cores (settings), the same bits at any count.
Image average(std::span<const Image> images, bool eight_bit,
              std::span<const std::string> names = {}, const BatchSettings& settings = {});

}  // namespace raster
}  // namespace wrinkle
