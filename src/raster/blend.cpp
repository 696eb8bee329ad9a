#include "wrinkle/raster/blend.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "../core/detail/parallel.hpp"
#include "wrinkle/core/error.hpp"

namespace wrinkle::raster {

namespace {

std::string upper(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (r.rfind("GL_", 0) == 0) r = r.substr(3);
  return r;
}

// The factor for channel c (0–2 color, 3 alpha), generic over the value type and "one".
template <class T>
T factor(BlendFactor f, int c, const T* s, const T* d, const T* k, T one) {
  switch (f) {
    case BlendFactor::zero:
      return T(0);
    case BlendFactor::one:
      return one;
    case BlendFactor::src_color:
      return s[c];
    case BlendFactor::one_minus_src_color:
      return one - s[c];
    case BlendFactor::dst_color:
      return d[c];
    case BlendFactor::one_minus_dst_color:
      return one - d[c];
    case BlendFactor::src_alpha:
      return s[3];
    case BlendFactor::one_minus_src_alpha:
      return one - s[3];
    case BlendFactor::dst_alpha:
      return d[3];
    case BlendFactor::one_minus_dst_alpha:
      return one - d[3];
    case BlendFactor::constant_color:
      return k[c];
    case BlendFactor::one_minus_constant_color:
      return one - k[c];
    case BlendFactor::constant_alpha:
      return k[3];
    case BlendFactor::one_minus_constant_alpha:
      return one - k[3];
    case BlendFactor::src_alpha_saturate:
      return c == 3 ? one : std::min(s[3], one - d[3]);
  }
  return T(0);
}

inline int mul8(int a, int b) {
  const int t = a * b;
  return (t + (t >> 8) + 0x80) >> 8;
}

}  // namespace

Eigen::Vector4d blend(const BlendState& st, const Eigen::Vector4d& src,
                      const Eigen::Vector4d& dst) {
  Eigen::Vector4d r;
  for (int c = 0; c < 4; ++c) {
    const bool a = c == 3;
    const BlendEquation eq = a ? st.equation_alpha : st.equation_rgb;
    if (eq == BlendEquation::min) {
      r[c] = std::min(src[c], dst[c]);
      continue;
    }
    if (eq == BlendEquation::max) {
      r[c] = std::max(src[c], dst[c]);
      continue;
    }
    const double fs =
        factor(a ? st.src_alpha : st.src_rgb, c, src.data(), dst.data(), st.constant.data(), 1.0);
    const double fd =
        factor(a ? st.dst_alpha : st.dst_rgb, c, src.data(), dst.data(), st.constant.data(), 1.0);
    const double x = fs * src[c], y = fd * dst[c];
    r[c] = eq == BlendEquation::add ? x + y : eq == BlendEquation::subtract ? x - y : y - x;
  }
  return r;
}

double gl_linear_to_srgb(double l) {
  if (!(l > 0)) return 0;
  if (l < 0.0031308) return 12.92 * l;
  if (l < 1) return 1.055 * std::pow(l, 0.41666) - 0.055;
  return 1;
}

double gl_srgb_to_linear(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

namespace {

// threshold[k - 1]: the least double whose encoding stores k (k = 1 … 255), found by bisection
// over the ordered bit patterns of positive doubles, so that the search below gives exactly
// unorm8(gl_linear_to_srgb(c)).
const std::array<double, 255>& srgb_thresholds() {
  static const std::array<double, 255> t = [] {
    std::array<double, 255> r{};
    const auto bits = [](double x) {
      std::uint64_t b;
      std::memcpy(&b, &x, 8);
      return b;
    };
    const auto value = [](std::uint64_t b) {
      double x;
      std::memcpy(&x, &b, 8);
      return x;
    };
    for (int k = 1; k <= 255; ++k) {
      std::uint64_t lo = bits(0.0), hi = bits(1.0);  // stores(lo) < k ≤ stores(hi)
      while (hi - lo > 1) {
        const std::uint64_t mid = lo + (hi - lo) / 2;
        (unorm8(gl_linear_to_srgb(value(mid))) >= k ? hi : lo) = mid;
      }
      r[static_cast<std::size_t>(k - 1)] = value(hi);
    }
    return r;
  }();
  return t;
}

}  // namespace

std::uint8_t srgb_encode8(double linear) {
  if (!(linear > 0)) return 0;
  if (linear >= 1) return 255;
  // start[i]: the byte stored at i / 4096, the lower end of the cell holding `linear`; the
  // steps are at least 1.5e-4 apart in linear, so at most two more lie inside a cell.
  constexpr int kCells = 4096;
  static const std::array<std::uint8_t, kCells> start = [] {
    std::array<std::uint8_t, kCells> r{};
    const std::array<double, 255>& t = srgb_thresholds();
    for (int i = 0; i < kCells; ++i)
      r[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(
          std::upper_bound(t.begin(), t.end(), static_cast<double>(i) / kCells) - t.begin());
    return r;
  }();
  const std::array<double, 255>& t = srgb_thresholds();
  int k = start[static_cast<std::size_t>(linear * kCells)];
  while (k < 255 && linear >= t[static_cast<std::size_t>(k)]) ++k;
  return static_cast<std::uint8_t>(k);
}

double srgb_decode8(std::uint8_t encoded) {
  static const std::array<double, 256> table = [] {
    std::array<double, 256> r{};
    for (int k = 0; k < 256; ++k) r[static_cast<std::size_t>(k)] = gl_srgb_to_linear(k / 255.0);
    return r;
  }();
  return table[encoded];
}

Rgba8 blend8(const BlendState& st, const Rgba8& src, const Rgba8& dst) {
  int s[4], d[4], k[4];
  for (int c = 0; c < 4; ++c) {
    s[c] = src[static_cast<std::size_t>(c)], d[c] = dst[static_cast<std::size_t>(c)];
    k[c] = static_cast<int>(std::lround(std::clamp(st.constant[c], 0.0, 1.0) * 255));
  }
  Rgba8 r;
  for (int c = 0; c < 4; ++c) {
    const bool a = c == 3;
    const BlendEquation eq = a ? st.equation_alpha : st.equation_rgb;
    int v;
    if (eq == BlendEquation::min) {
      v = std::min(s[c], d[c]);
    } else if (eq == BlendEquation::max) {
      v = std::max(s[c], d[c]);
    } else {
      const int x = mul8(s[c], factor(a ? st.src_alpha : st.src_rgb, c, s, d, k, 255));
      const int y = mul8(d[c], factor(a ? st.dst_alpha : st.dst_rgb, c, s, d, k, 255));
      v = eq == BlendEquation::add        ? std::min(255, x + y)
          : eq == BlendEquation::subtract ? std::max(0, x - y)
                                          : std::max(0, y - x);
    }
    r[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(v);
  }
  return r;
}

BlendFactor parse_blend_factor(std::string_view name) {
  if (const std::optional<BlendFactor> f = kBlendFactorNames.find(upper(name))) return *f;
  throw ArgumentError("unknown blend factor '" + std::string(name) + "' (one of " +
                      kBlendFactorNames.list() + ")");
}

BlendEquation parse_blend_equation(std::string_view name) {
  if (const std::optional<BlendEquation> e = kBlendEquationNames.find(upper(name))) return *e;
  throw ArgumentError("unknown blend equation '" + std::string(name) + "' (one of " +
                      kBlendEquationNames.list() + ")");
}

namespace {
std::vector<std::string_view> split_commas(std::string_view s) {
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    const std::size_t c = s.find(',', start);
    parts.push_back(
        s.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start));
    if (c == std::string_view::npos) return parts;
    start = c + 1;
  }
}
}  // namespace

void parse_blend_func(std::string_view func, BlendState& st) {
  const auto f = split_commas(func);
  if (f.size() != 2 && f.size() != 4)
    throw ArgumentError("expected SRC,DST or SRC,DST,SRC_ALPHA,DST_ALPHA, got '" +
                        std::string(func) + "'");
  st.src_rgb = parse_blend_factor(f[0]), st.dst_rgb = parse_blend_factor(f[1]);
  st.src_alpha = f.size() == 4 ? parse_blend_factor(f[2]) : st.src_rgb;
  st.dst_alpha = f.size() == 4 ? parse_blend_factor(f[3]) : st.dst_rgb;
}

void parse_blend_equations(std::string_view equation, BlendState& st) {
  const auto e = split_commas(equation);
  if (e.size() != 1 && e.size() != 2)
    throw ArgumentError("expected EQ or EQ,EQ_ALPHA, got '" + std::string(equation) + "'");
  st.equation_rgb = parse_blend_equation(e[0]);
  st.equation_alpha = e.size() == 2 ? parse_blend_equation(e[1]) : st.equation_rgb;
}

void parse_blend_constant(std::string_view constant, BlendState& st) {
  const auto k = split_commas(constant);
  if (k.size() != 4) throw ArgumentError("expected r,g,b,a, got '" + std::string(constant) + "'");
  for (std::size_t c = 0; c < 4; ++c) {
    double x;
    const auto r = std::from_chars(k[c].data(), k[c].data() + k[c].size(), x);
    if (r.ec != std::errc() || r.ptr != k[c].data() + k[c].size() || !std::isfinite(x))
      throw ArgumentError("'" + std::string(k[c]) + "' is not a finite number");
    st.constant[static_cast<Eigen::Index>(c)] = x;
  }
}

std::string to_string(BlendFactor f) { return std::string(kBlendFactorNames.name(f)); }
std::string to_string(BlendEquation e) { return std::string(kBlendEquationNames.name(e)); }

namespace {
BlendState average_state(std::size_t n) {
  BlendState st;
  st.src_rgb = st.src_alpha = BlendFactor::constant_alpha;
  st.dst_rgb = st.dst_alpha = BlendFactor::one;
  st.constant = Eigen::Vector4d(0, 0, 0, 1.0 / static_cast<double>(n));
  return st;
}
}  // namespace

Eigen::Vector4d blend_average(std::span<const Eigen::Vector4d> sources) {
  if (sources.empty()) throw ArgumentError("blend_average: no images");
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (const Eigen::Vector4d& s : sources) sum += s;
  return sum / static_cast<double>(sources.size());
}

Rgba8 blend_average8(std::span<const Rgba8> sources) {
  if (sources.empty()) throw ArgumentError("blend_average8: no images");
  const BlendState st = average_state(sources.size());
  Rgba8 d = {0, 0, 0, 0};
  for (const Rgba8& s : sources) d = blend8(st, s, d);
  return d;
}

namespace {

Rgba8 quantize8(const Eigen::Vector4d& x) {
  Rgba8 q;
  for (int c = 0; c < 4; ++c)
    q[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(x[c] * 255));
  return q;
}

std::string size_text(const Image& img) {
  return std::to_string(img.width()) + " x " + std::to_string(img.height());
}

void store(Image& out, int x, int y, const Eigen::Vector4d& r) {
  for (int c = 0; c < 4; ++c) out.at(x, y, c) = static_cast<float>(r[c]);
}

void store8(Image& out, int x, int y, const Rgba8& r) {
  for (int c = 0; c < 4; ++c)
    out.at(x, y, c) = static_cast<float>(r[static_cast<std::size_t>(c)] / 255.0);
}

}  // namespace

// Rows per piece of the image-wide loops: a 1080p image is 68 pieces.
constexpr std::size_t kRowsPerPiece = 16;

Image composite(const Image& src, const Image& dst, const BlendState& state, bool eight_bit,
                std::string_view src_name, std::string_view dst_name,
                const BatchSettings& settings) {
  if (src.width() != dst.width() || src.height() != dst.height())
    throw ArgumentError("composite: " + std::string(src_name) + " is " + size_text(src) + " but " +
                        std::string(dst_name) + " is " + size_text(dst));
  Image out(src.width(), src.height(), 4);
  const detail::ThreadScope scope(settings.threads);
  detail::parallel_pieces(static_cast<std::size_t>(src.height()), kRowsPerPiece, thread_count(),
                          [&](std::size_t first, std::size_t last) {
                            for (int y = static_cast<int>(first); y < static_cast<int>(last); ++y)
                              for (int x = 0; x < src.width(); ++x) {
                                const Eigen::Vector4d s = src.texel(x, y), d = dst.texel(x, y);
                                if (eight_bit)
                                  store8(out, x, y, blend8(state, quantize8(s), quantize8(d)));
                                else
                                  store(out, x, y, blend(state, s, d));
                              }
                          });
  return out;
}

Image average(std::span<const Image> images, bool eight_bit, std::span<const std::string> names,
              const BatchSettings& settings) {
  if (images.size() < 2) throw ArgumentError("average: give at least two images");
  if (!names.empty() && names.size() != images.size())
    throw ArgumentError("average: " + std::to_string(names.size()) + " names for " +
                        std::to_string(images.size()) + " images");
  const auto name = [&](std::size_t i) {
    return names.empty() ? "image " + std::to_string(i + 1) : names[i];
  };
  for (std::size_t i = 1; i < images.size(); ++i)
    if (images[i].width() != images[0].width() || images[i].height() != images[0].height())
      throw ArgumentError("average: " + name(i) + " is " + size_text(images[i]) + " but " +
                          name(0) + " is " + size_text(images[0]));
  const int W = images[0].width(), H = images[0].height();
  Image out(W, H, 4);
  const detail::ThreadScope scope(settings.threads);
  detail::parallel_pieces(static_cast<std::size_t>(H), kRowsPerPiece, thread_count(),
                          [&](std::size_t first, std::size_t last) {
                            std::vector<Rgba8> px8(images.size());
                            std::vector<Eigen::Vector4d> px(images.size());
                            for (int y = static_cast<int>(first); y < static_cast<int>(last); ++y)
                              for (int x = 0; x < W; ++x) {
                                for (std::size_t i = 0; i < images.size(); ++i) {
                                  px[i] = images[i].texel(x, y);
                                  px8[i] = quantize8(px[i]);
                                }
                                if (eight_bit)
                                  store8(out, x, y, blend_average8(px8));
                                else
                                  store(out, x, y, blend_average(px));
                              }
                          });
  return out;
}

}  // namespace wrinkle::raster
