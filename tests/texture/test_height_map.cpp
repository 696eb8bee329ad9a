#include <cmath>
#include <filesystem>
#include <random>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

TEST_CASE("Height-map derivatives match central differences away from texel boundaries",
          "[height_map]") {
  Image img(12, 9, 1);
  std::mt19937 rng(3);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 12; ++x)
      img.at(x, y, 0) = static_cast<float>(static_cast<double>(rng() % 1000) / 1000.0);
  for (Wrap w : {Wrap::repeat, Wrap::clamp_to_edge, Wrap::mirrored_repeat}) {
    const HeightMap h(img, 0.05, w);
    const double e = 1e-7;
    int checked = 0;
    for (const Vec2& q : test::random_points(400, 52, 0.0, 1.0)) {
      // Stay 1e-4 texel away from texel centers, where the second derivative jumps.
      const double fx = q.x() * 12 - 0.5 - std::floor(q.x() * 12 - 0.5),
                   fy = q.y() * 9 - 0.5 - std::floor(q.y() * 9 - 0.5);
      if (std::min({fx, 1 - fx, fy, 1 - fy}) < 1e-4) continue;
      const BumpSample b = h.eval(q.x(), q.y());
      const double du = (h.eval(q.x() + e, q.y()).d - h.eval(q.x() - e, q.y()).d) / (2 * e);
      const double dv = (h.eval(q.x(), q.y() + e).d - h.eval(q.x(), q.y() - e).d) / (2 * e);
      const double scale = std::abs(b.d_u) + std::abs(b.d_v) + 1e-3;
      CHECK(std::abs(du - b.d_u) <= 1e-7 * scale);
      CHECK(std::abs(dv - b.d_v) <= 1e-7 * scale);
      ++checked;
    }
    CHECK(checked > 350);
  }
}

TEST_CASE("Height map interpolates texel centers and is C1 across texel boundaries",
          "[height_map]") {
  Image img(6, 6, 1);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) img.at(x, y, 0) = static_cast<float>(std::sin(x) * std::cos(y));
  const HeightMap h(img, 2.0);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x)
      CHECK(h.eval((x + 0.5) / 6, (y + 0.5) / 6).d == Approx(2 * img.at(x, y, 0)).margin(1e-12));
  // The derivative is continuous across a texel center (where the kernel pieces meet).
  const double c = 2.5 / 6, e = 1e-9;
  CHECK(h.eval(c - e, 0.3).d_u == Approx(h.eval(c + e, 0.3).d_u).margin(1e-6));
}

TEST_CASE("The image bump spec reads its file and names errors", "[height_map][spec]") {
  Image img(4, 4, 1);
  img.at(1, 2, 0) = 1.0f;
  const std::string path =
      (std::filesystem::temp_directory_path() / "wrinkle_height_spec.png").string();
  write_png(path, img, 16);
  const auto b = make_displacement(R"({"type":"image","path":")" + path +
                                   R"(","amplitude":0.1,"wrap":"clamp-to-edge"})");
  CHECK(b->eval(1.5 / 4, 2.5 / 4).d == Approx(0.1).margin(1e-12));
  CHECK_THROWS_WITH(make_displacement(R"({"type":"image","path":"/none.png","amplitude":1})"),
                    Catch::Contains("/none.png"));
  CHECK_THROWS_WITH(
      make_displacement(R"({"type":"image","path":")" + path + R"(","amplitude":1,"wrap":"tile"})"),
      Catch::Contains("bump.wrap"));
  CHECK_THROWS_WITH(
      make_displacement(R"({"type":"image","path":")" + path + R"(","amplitude":1,"channel":2})"),
      Catch::Contains("bump.channel"));
  std::remove(path.c_str());
}
