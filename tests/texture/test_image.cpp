#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <catch2/catch.hpp>
#include <unistd.h>

#include "test_common.hpp"

using namespace wrinkle;

namespace {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("wrinkle_img_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// An image of random k/(2^bits − 1) values, so that quantization is exact.
Image random_image(int w, int h, int c, int bits, unsigned seed) {
  std::mt19937 rng(seed);
  const double maxv = bits == 16 ? 65535 : 255;
  Image img(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k)
        img.at(x, y, k) =
            static_cast<float>(static_cast<double>(rng() % static_cast<unsigned>(maxv + 1)) / maxv);
  return img;
}

bool same(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels())
    return false;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int c = 0; c < a.channels(); ++c)
        if (a.at(x, y, c) != b.at(x, y, c)) return false;
  return true;
}

std::vector<unsigned char> bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void put(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::uint32_t crc32(const unsigned char* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

}  // namespace

TEST_CASE("PNG (8 and 16 bit, 1-4 channels) and EXR round trips are bit-exact", "[image]") {
  for (int bits : {8, 16})
    for (int c = 1; c <= 4; ++c) {
      const Image img = random_image(13, 7, c, bits, static_cast<unsigned>(bits * 10 + c));
      const std::string path = temp("rt.png");
      write_png(path, img, bits);
      ImageInfo info;
      const Image back = read_image(path, &info);
      INFO(bits << " bits, " << c << " channels");
      CHECK(info.bits == bits);
      CHECK(same(img, back));
      std::remove(path.c_str());
    }
  for (int c : {1, 2, 3, 4}) {
    Image img(9, 5, c);
    std::mt19937 rng(c);
    std::uniform_real_distribution<float> U(-10, 10);
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 9; ++x)
        for (int k = 0; k < c; ++k) img.at(x, y, k) = U(rng);
    const std::string path = temp("rt.exr");
    write_exr(path, img);
    const Image back = read_image(path);
    CHECK(same(img, back));
    std::remove(path.c_str());
  }
}

TEST_CASE("Row 0 is the bottom row: t = 0 is the bottom of the image as displayed", "[image]") {
  // Written independently of libspng (tests/data/README.md): white at the top-left only.
  const Image img = read_image(std::string(WRINKLE_TEST_DATA) + "/top_left_white.png");
  REQUIRE(img.width() == 2);
  CHECK(img.at(0, 1, 0) == 1.0f);  // top row = row 1
  CHECK(img.at(0, 0, 0) == 0.0f);
  CHECK(img.at(1, 1, 0) == 0.0f);
}

TEST_CASE("Corrupt, truncated, oversized and unknown images are refused by name", "[image]") {
  const Image img = random_image(16, 16, 3, 8, 3);
  const std::string good = temp("good.png");
  write_png(good, img);
  const std::vector<unsigned char> png = bytes(good);

  const std::string truncated = temp("truncated.png");
  put(truncated, std::vector<unsigned char>(
                     png.begin(), png.begin() + static_cast<std::ptrdiff_t>(png.size() / 2)));
  CHECK_THROWS_WITH(read_image(truncated), Catch::Contains(truncated));

  std::vector<unsigned char> corrupt = png;
  corrupt[png.size() / 2] ^= 0x5a;  // inside the image data: the chunk CRC no longer matches
  const std::string corrupt_path = temp("corrupt.png");
  put(corrupt_path, corrupt);
  CHECK_THROWS_WITH(read_image(corrupt_path),
                    Catch::Contains(corrupt_path) && Catch::Contains("not a valid PNG"));

  // A valid IHDR claiming 20000 × 20000: refused before any allocation.
  std::vector<unsigned char> big = png;
  const unsigned char side[4] = {0x00, 0x00, 0x4e, 0x20};
  std::copy(side, side + 4, big.begin() + 16);
  std::copy(side, side + 4, big.begin() + 20);
  const std::uint32_t crc = crc32(big.data() + 12, 17);
  for (int k = 0; k < 4; ++k)
    big[29 + static_cast<std::size_t>(k)] = static_cast<unsigned char>(crc >> (24 - 8 * k));
  const std::string big_path = temp("big.png");
  put(big_path, big);
  CHECK_THROWS_WITH(read_image(big_path),
                    Catch::Contains(big_path) && Catch::Contains("too large"));

  const std::string exr = temp("bad.exr");
  put(exr, std::vector<unsigned char>(png.begin(), png.end()));
  CHECK_THROWS_WITH(read_image(exr), Catch::Contains(exr) && Catch::Contains("not a valid EXR"));
  Image e(8, 8, 4);
  const std::string good_exr = temp("good.exr");
  write_exr(good_exr, e);
  const std::vector<unsigned char> eb = bytes(good_exr);
  const std::string short_exr = temp("short.exr");
  put(short_exr, std::vector<unsigned char>(
                     eb.begin(), eb.begin() + static_cast<std::ptrdiff_t>(eb.size() * 2 / 3)));
  CHECK_THROWS_WITH(read_image(short_exr), Catch::Contains(short_exr));

  // An EXR whose header claims 20000 × 20000 (no pixels written): refused from the header.
  const std::string big_exr = temp("big.exr");
  {
    Imf::Header header(20000, 20000);
    header.channels().insert("R", Imf::Channel(Imf::HALF));
    Imf::OutputFile file(big_exr.c_str(), header);
  }
  CHECK_THROWS_WITH(read_image(big_exr),
                    Catch::Contains(big_exr) && Catch::Contains("exceeds 16384"));
  std::remove(big_exr.c_str());

  // Found by fuzzing: OpenEXR allocates an attribute's declared size before reading it (a
  // 300-byte file made it allocate 20 MB). Sizes beyond the file are refused first.
  {
    std::vector<unsigned char> lie = eb;
    const std::string key = "compression";
    const auto at = std::search(lie.begin(), lie.end(), key.begin(), key.end());
    REQUIRE(at != lie.end());
    const auto size =
        at + 2 * static_cast<std::ptrdiff_t>(key.size() + 1);  // "compression\0compression\0"
    REQUIRE(*size == 1);
    size[0] = 0xff, size[1] = 0xff, size[2] = 0xff, size[3] = 0x7f;  // 2^31 − 1 bytes
    const std::string lie_exr = temp("lie.exr");
    put(lie_exr, lie);
    CHECK_THROWS_WITH(read_image(lie_exr),
                      Catch::Contains(lie_exr) &&
                          Catch::Contains("attribute 'compression' declares 2147483647 bytes"));
    std::remove(lie_exr.c_str());
  }
  // Found by fuzzing: a channel list shorter than its declared size desynchronized OpenEXR's
  // header reader, which then allocated 1.6 GB for a garbage attribute size.
  CHECK_THROWS_WITH(read_image(std::string(WRINKLE_TEST_DATA) + "/bad/chlist_desync.exr"),
                    Catch::Contains("the channel list does not fill its size"));
  // A data window within the side limit but over the memory budget: refused from the prescan.
  {
    const std::string wide = temp("wide.exr");
    {
      Imf::Header header(16000, 16000);
      header.channels().insert("R", Imf::Channel(Imf::HALF));
      Imf::OutputFile file(wide.c_str(), header);
    }
    set_memory_budget(std::size_t{64} << 20);
    CHECK_THROWS_WITH(read_image(wide),
                      Catch::Contains(wide) && Catch::Contains("over the memory budget"));
    set_memory_budget(0);
    std::remove(wide.c_str());
  }

  CHECK_THROWS_WITH(read_image(temp("x.tga")), Catch::Contains("unknown image format"));
  CHECK_THROWS_WITH(read_image(temp("missing.png")), Catch::Contains("cannot open"));
  CHECK_THROWS_AS(Image(16385, 1, 1), ImageError);
  for (const std::string& p : {good, truncated, corrupt_path, big_path, exr, good_exr, short_exr})
    std::remove(p.c_str());
}

TEST_CASE("A failed write keeps the previous file intact", "[image]") {
  const std::string path = temp("keep.png");
  const Image img = random_image(4, 4, 3, 8, 5);
  write_png(path, img);
  const std::vector<unsigned char> before = bytes(path);
  CHECK_THROWS_AS(write_png(path, img, 12), ImageError);  // unsupported depth: nothing written
  CHECK(bytes(path) == before);
  CHECK_THROWS_AS(write_png("/nonexistent-folder/x.png", img), ImageError);
  CHECK_FALSE(std::filesystem::exists("/nonexistent-folder/x.png"));
  std::remove(path.c_str());
}

TEST_CASE("sRGB transfer functions invert each other", "[image]") {
  for (double x = 0; x <= 1.0; x += 1.0 / 64)
    CHECK(linear_to_srgb(srgb_to_linear(x)) == Approx(x).margin(1e-12));
  CHECK(srgb_to_linear(0.5) == Approx(0.21404114).epsilon(1e-7));
}
