// The PNG writer (src/texture/png_encode.cpp) against the format: every file is read back by
// libspng (read_image) and, independently, its chunks are walked and its zlib stream inflated
// here, which checks the chunk CRCs, the zlib header and the Adler-32 of the filtered rows.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>
#include <zlib.h>

#include "../../src/texture/detail/png_encode.hpp"
#include "test_common.hpp"

using namespace wrinkle;

namespace {

std::uint32_t get32(const unsigned char* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

// The chunks' types in order and the inflated IDAT stream; fails the test on a bad CRC or stream.
struct Walked {
  std::vector<std::string> types;
  std::vector<unsigned char> rows;
};
Walked walk(const std::vector<unsigned char>& png) {
  Walked r;
  REQUIRE(png.size() >= 8);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  REQUIRE(std::equal(signature, signature + 8, png.begin()));
  std::vector<unsigned char> stream;
  for (std::size_t i = 8; i < png.size();) {
    REQUIRE(i + 12 <= png.size());
    const std::uint32_t n = get32(&png[i]);
    REQUIRE(i + 12 + n <= png.size());
    const auto crc = static_cast<std::uint32_t>(::crc32(0, &png[i + 4], n + 4));
    REQUIRE(crc == get32(&png[i + 8 + n]));
    r.types.emplace_back(reinterpret_cast<const char*>(&png[i + 4]), 4);
    if (r.types.back() == "IDAT") stream.insert(stream.end(), &png[i + 8], &png[i + 8 + n]);
    i += 12 + n;
  }
  r.rows.resize(64 << 20);
  uLongf size = static_cast<uLongf>(r.rows.size());
  REQUIRE(uncompress(r.rows.data(), &size, stream.data(), static_cast<uLong>(stream.size())) ==
          Z_OK);  // zlib checks the header's check bits and the Adler-32
  r.rows.resize(size);
  return r;
}

enum class Kind { smooth, noise, few };  // few: four levels, where Paeth's ties decide
Image noise(int w, int h, int c, unsigned seed, Kind kind) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(-0.1f, 1.1f);  // some values clamp
  Image img(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k)
        img.at(x, y, k) =
            kind == Kind::smooth
                ? static_cast<float>(0.5 + 0.4 * std::sin(0.05 * x + 0.3 * k) * std::cos(0.07 * y))
            : kind == Kind::noise ? U(rng)
                                  : static_cast<float>(60 + 40 * (rng() % 4)) / 255.0f;
  return img;
}

// What the file must hold: round(clamp(x, 0, 1) · (2^bits − 1)) per sample.
bool holds(const Image& written, const Image& read, int bits) {
  const double maxv = bits == 16 ? 65535 : 255;
  for (int y = 0; y < written.height(); ++y)
    for (int x = 0; x < written.width(); ++x)
      for (int c = 0; c < written.channels(); ++c) {
        const long q =
            std::lround(std::clamp(static_cast<double>(written.at(x, y, c)), 0.0, 1.0) * maxv);
        if (std::lround(static_cast<double>(read.at(x, y, c)) * maxv) != q) return false;
      }
  return true;
}

}  // namespace

TEST_CASE("PNG writer: strips, filters and levels decode to the quantized image", "[image][png]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 34; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 70), h = 1 + static_cast<int>(rng() % 60);
    const int c = 1 + trial % 4, bits = trial % 8 < 4 ? 8 : 16;
    const Kind kind = trial >= 24 ? Kind::few : trial % 3 == 0 ? Kind::smooth : Kind::noise;
    const Image img = noise(w, h, c, static_cast<unsigned>(trial), kind);
    detail::PngEncoding how;
    how.level = 1 + trial % 9;
    // Each filter alone, all five, sub|up; then each alone again on few levels.
    how.filters = trial < 5 ? 1 << trial : trial < 10 ? 31 : trial < 24 ? 6 : 1 << (trial % 5);
    how.strip_bytes = static_cast<int>(1 + rng() % 900);  // one row to many per strip
    INFO(w << " x " << h << ", " << c << " channels, " << bits << " bits, level " << how.level
           << ", filters " << how.filters << ", strip " << how.strip_bytes << " bytes");
    const std::vector<unsigned char> png = detail::encode_png(img, bits, "test", how);
    const Walked file = walk(png);
    REQUIRE(file.types.front() == "IHDR");
    REQUIRE(file.types.back() == "IEND");
    const std::size_t stride = static_cast<std::size_t>(w * c * bits / 8) + 1;
    REQUIRE(file.rows.size() == stride * static_cast<std::size_t>(h));
    for (int y = 0; y < h; ++y) {  // every row's filter byte is one of the allowed filters
      const int type = file.rows[static_cast<std::size_t>(y) * stride];
      REQUIRE(type < 5);
      CHECK((how.filters >> type & 1));
    }
    ImageInfo info;
    const Image back = decode_png(png, "test", &info);
    CHECK(info.bits == bits);
    CHECK(back.channels() == c);
    CHECK(holds(img, back, bits));
  }
}

TEST_CASE("PNG writer: the file is the same at 1, 2 and 3 threads", "[image][png]") {
  const Image img = noise(300, 200, 4, 3, Kind::noise);
  detail::PngEncoding how;
  how.strip_bytes = 20000;  // 16 rows of 1201 bytes a strip: 13 strips
  how.threads = 1;
  const std::vector<unsigned char> one = detail::encode_png(img, 8, "test", how);
  CHECK(walk(one).types.size() == 2 + 13);  // IHDR, one IDAT a strip, IEND
  for (int threads : {2, 3}) {
    how.threads = threads;
    CHECK(detail::encode_png(img, 8, "test", how) == one);
  }
}

TEST_CASE("PNG writer: quantization rounds half away from zero, clamps, and writes NaN as 0",
          "[image][png]") {
  // Values on and beside the rounding boundaries (k + ½) / 255 and the ends.
  std::vector<float> values = {0.0f,
                               -0.0f,
                               1.0f,
                               -1.0f,
                               2.0f,
                               std::numeric_limits<float>::infinity(),
                               -std::numeric_limits<float>::infinity(),
                               1e-30f};
  for (int k = 0; k < 255; ++k) {
    const auto b = static_cast<float>((k + 0.5) / 255.0);
    values.push_back(b);
    values.push_back(std::nextafter(b, 0.0f));
    values.push_back(std::nextafter(b, 1.0f));
  }
  Image img(static_cast<int>(values.size()), 1, 1);
  for (std::size_t i = 0; i < values.size(); ++i) img.at(static_cast<int>(i), 0, 0) = values[i];
  for (int bits : {8, 16}) {
    INFO(bits << " bits");
    CHECK(holds(img, decode_png(detail::encode_png(img, bits, "test"), "test"), bits));
  }
  Image nan(2, 1, 1);
  nan.at(0, 0, 0) = std::numeric_limits<float>::quiet_NaN();
  nan.at(1, 0, 0) = 1.0f;
  const Image back = decode_png(detail::encode_png(nan, 8, "test"), "test");
  CHECK(back.at(0, 0, 0) == 0.0f);
  CHECK(back.at(1, 0, 0) == 1.0f);
}

TEST_CASE("PNG writer: RGBA8 bytes give the file of the same image in floats", "[image][png]") {
  std::mt19937 rng(11);
  const int w = 77, h = 41;
  std::vector<std::uint8_t> bytes(4 * w * h);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng() % 256);
  Image img(w, h, 4);  // row 0 of both is the bottom row
  for (std::size_t i = 0; i < bytes.size(); ++i)
    img.data()[i] = static_cast<float>(bytes[i]) / 255.0f;
  detail::PngEncoding how;
  how.strip_bytes = 1000;
  CHECK(detail::encode_png_rgba8(bytes, w, h, "bytes", how) ==
        detail::encode_png(img, 8, "img", how));
  CHECK_THROWS_WITH(detail::encode_png_rgba8(std::span(bytes).first(100), w, h, "short.png"),
                    Catch::Contains("short.png") && Catch::Contains("not an RGBA8 image"));
}
