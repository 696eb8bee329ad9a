// The shadow map's depth rasterizer and PCF lookup (src/raster/render_shadow.cpp) against their
// definitions written out one texel and one point at a time: eight lanes per step, tails, map
// edges and maps narrower than a vector must give the same bits. Likewise the MSAA coverage
// scans for two samples a register against the general loop.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "../../src/raster/detail/pipeline.hpp"

using namespace wrinkle;
using wrinkle::detail::pipeline::DepthTri;

namespace {

// The definition: every center raster::scan covers in rows [ry0, ry1] takes
// min(depth, float(depth_at + offset)).
void draw_reference(const DepthTri& d, int ry0, int ry1, int size, float* depth) {
  raster::scan(d.s, 0, ry0, size - 1, ry1, [&](int x, int y) {
    const double z = raster::depth_at(d.s, x + 0.5, y + 0.5);
    float& t = depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(size) +
                     static_cast<std::size_t>(x)];
    t = std::min(t, static_cast<float>(z + d.offset));
  });
}

// GL's LINEAR depth comparison: the four nearest texels (clamped to the edge) compared with
// the float depth, weighted bilinearly; a row in a band nothing was drawn in counts as lit.
double pcf_reference(const std::vector<float>& depth, const std::vector<std::int32_t>& used,
                     int size, double x, double y, double z) {
  const double fx = std::floor(x), fy = std::floor(y), ax = x - fx, ay = y - fy;
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const double wx[2] = {1 - ax, ax}, wy[2] = {1 - ay, ay};
  const float zf = static_cast<float>(z);
  double lit = 0;
  for (int j = 0; j < 2; ++j) {
    const int row = std::clamp(iy + j, 0, size - 1);
    if (!used[static_cast<std::size_t>(row / detail::pipeline::kShadowBand)]) {
      lit += wy[j];
      continue;
    }
    double s = 0;
    for (int i = 0; i < 2; ++i) {
      const int col = std::clamp(ix + i, 0, size - 1);
      s += zf <= depth[static_cast<std::size_t>(row) * static_cast<std::size_t>(size) +
                       static_cast<std::size_t>(col)]
               ? wx[i]
               : 0.0;
    }
    lit += wy[j] * s;
  }
  return lit;
}

}  // namespace

TEST_CASE("The shadow-map rasterizer draws the texels and depths of the scan, bit for bit",
          "[shadow][issue19]") {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(0, 1);
  int drawn = 0, wide = 0;
  for (int size : {1, 3, 7, 8, 9, 16, 37, 130}) {
    for (int trial = 0; trial < 300; ++trial) {
      // Vertices a little outside the map too (the box is clamped), small and large triangles.
      const double scale = trial % 3 == 0 ? size * 1.2 : std::max(2.0, size * 0.15);
      const double cx = unit(rng) * size, cy = unit(rng) * size;
      raster::WinVertex w[3];
      for (auto& v : w) {
        v = {cx + (unit(rng) - 0.5) * scale, cy + (unit(rng) - 0.5) * scale, unit(rng), 1.0};
        if (trial % 4 == 1)  // on texel centers: edges through centers, where the top-left rule
          v.x = std::floor(v.x) + 0.5, v.y = std::floor(v.y) + 0.5;  // decides
      }
      DepthTri d;
      if (!raster::setup(w, trial % 2 == 0, size, size, d.s)) continue;
      d.offset = unit(rng) < 0.3 ? 0.0 : 1e-3 * unit(rng);
      std::vector<float> map(static_cast<std::size_t>(size) * static_cast<std::size_t>(size));
      for (float& t : map)
        t = unit(rng) < 0.5 ? std::numeric_limits<float>::infinity()
                            : static_cast<float>(unit(rng));
      std::vector<float> expect = map;
      const int ry0 = static_cast<int>(unit(rng) * size),
                ry1 = std::min(size - 1, ry0 + static_cast<int>(unit(rng) * size));
      draw_reference(d, ry0, ry1, size, expect.data());
      detail::pipeline::draw_depth(d, ry0, ry1, size, map.data());
      INFO("size " << size << ", trial " << trial);
      REQUIRE(std::memcmp(map.data(), expect.data(), map.size() * sizeof(float)) == 0);
      ++drawn;
      wide += d.s.x1 - d.s.x0 >= 8;
    }
  }
  CHECK(drawn > 1000);
  CHECK(wide > 100);  // boxes of more than one vector of eight texels
}

TEST_CASE("The PCF lookup of eight points at a time gives GL's LINEAR comparison, bit for bit",
          "[shadow][issue19]") {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int size : {1, 5, 64, 200}) {
    const int bands = (size + detail::pipeline::kShadowBand - 1) / detail::pipeline::kShadowBand;
    std::vector<float> depth(static_cast<std::size_t>(size) * static_cast<std::size_t>(size));
    for (float& t : depth)
      t = unit(rng) < 0.2 ? std::numeric_limits<float>::infinity() : static_cast<float>(unit(rng));
    std::vector<std::int32_t> used(static_cast<std::size_t>(bands));
    for (std::size_t b = 0; b < used.size(); ++b) used[b] = b % 3 != 1;
    for (std::size_t n = 0; n <= 40; ++n) {
      std::vector<double> x(n), y(n), z(n), out(n, -7.0);
      std::vector<unsigned char> ok(n), wanted(n);
      for (std::size_t k = 0; k < n; ++k) {
        x[k] = (unit(rng) * 1.2 - 0.1) * size - 0.5, y[k] = (unit(rng) * 1.2 - 0.1) * size - 0.5;
        if (k % 5 == 0) x[k] = std::round(x[k]);  // on a texel center: weights 1 and 0
        // Sometimes exactly a texel's depth (the comparison is <=), sometimes any depth.
        const std::size_t at =
            static_cast<std::size_t>(unit(rng) * static_cast<double>(depth.size()));
        z[k] = k % 3 == 0 && std::isfinite(depth[at]) ? depth[at] : unit(rng);
        ok[k] = unit(rng) < 0.9, wanted[k] = unit(rng) < 0.8;
      }
      detail::pipeline::pcf_kernel(depth.data(), used.data(), size, x.data(), y.data(), z.data(),
                                   ok.data(), wanted.data(), n, out.data());
      for (std::size_t k = 0; k < n; ++k) {
        const double expect = !wanted[k] ? -7.0
                              : !ok[k]   ? 1.0
                                         : pcf_reference(depth, used, size, x[k], y[k], z[k]);
        INFO("size " << size << ", n " << n << ", point " << k);
        REQUIRE(std::memcmp(&out[k], &expect, sizeof expect) == 0);
      }
    }
  }
}

TEST_CASE("The SSE2 sample scans cover what the general scan covers, sample for sample",
          "[msaa][issue20]") {
  // scan_samples<2, 4, 8> test two samples a register, and in each row only the run some sample
  // reaches; scan_samples<0> is the loop a build without SSE2 takes, at every pixel of the box.
  std::mt19937_64 rng(2020);
  std::uniform_real_distribution<double> unit(0, 1);
  const int W = 23, H = 17;
  long long covered = 0;
  for (int samples : {2, 4, 8}) {
    const raster::SamplePattern& sp = raster::sample_pattern(samples);
    for (int trial = 0; trial < 400; ++trial) {
      raster::WinVertex w[3];
      for (auto& v : w) v = {unit(rng) * W * 1.2 - 2, unit(rng) * H * 1.2 - 2, unit(rng), 1.0};
      if (trial % 2 == 1) {  // a sliver thinner than a pixel at a shallow slope
        const double y = unit(rng) * H, rise = (unit(rng) - 0.5) * 6, thick = 0.05 + unit(rng);
        w[0] = {-1, y, 0.5, 1}, w[1] = {W + 1.0, y + rise, 0.5, 1};
        w[2] = {W + 1.0, y + rise + thick, 0.5, 1};
      }
      raster::Setup s;
      if (!raster::setup(w, false, W, H, s, true)) continue;
      std::vector<unsigned> fast(static_cast<std::size_t>(W * H), 0), general = fast;
      const auto into = [&](std::vector<unsigned>& m) {
        return
            [&m](int x, int y, unsigned mask) { m[static_cast<std::size_t>(y * W + x)] |= mask; };
      };
      if (samples == 2) raster::scan_samples<2>(s, sp, 0, 0, W - 1, H - 1, into(fast));
      if (samples == 4) raster::scan_samples<4>(s, sp, 0, 0, W - 1, H - 1, into(fast));
      if (samples == 8) raster::scan_samples<8>(s, sp, 0, 0, W - 1, H - 1, into(fast));
      raster::scan_samples<0>(s, sp, 0, 0, W - 1, H - 1, into(general));
      INFO(samples << " samples, trial " << trial);
      REQUIRE(fast == general);
      for (const unsigned m : general) covered += std::popcount(m);
    }
  }
  CHECK(covered > 20000);  // the triangles did cover samples
}

TEST_CASE("TriList: a chunk's slice, then its own vector past the slice", "[raster]") {
  using wrinkle::detail::pipeline::Tri;
  using wrinkle::detail::pipeline::TriList;
  std::vector<Tri> slice(3);
  TriList list;
  for (int round = 0; round < 2; ++round) {  // reset reuses the list, as a cached render does
    list.reset(slice.data(), slice.size());
    for (int i = 0; i < 7; ++i) {
      list.next().triangle = -1;  // set up, then rejected: never committed, so not listed
      REQUIRE(list.size() == static_cast<std::size_t>(i));
      Tri& t = list.next();
      t = Tri{};
      t.triangle = 10 * round + i;
      list.commit();
      REQUIRE(list.size() == static_cast<std::size_t>(i + 1));
      CHECK(list.in_slice() == (i < 3 ? list.size() : 0));
      for (int k = 0; k <= i; ++k)
        CHECK(list[static_cast<std::size_t>(k)].triangle == 10 * round + k);
      CHECK(list.end() - list.begin() == i + 1);
    }
    CHECK(slice[2].triangle == 10 * round + 2);  // the first three went into the slice
  }
}
