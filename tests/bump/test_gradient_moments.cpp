// Gradient moments over footprints (Displacement::gradient_moments) and the normal's spread
// (normal_spread_batch): the filtering behind specular_aa (docs/MATH.md §5.2).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "test_common.hpp"
#include "wrinkle/bump/formula.hpp"
#include "wrinkle/scene/scene.hpp"

using namespace wrinkle;

namespace {

// Monte Carlo moments of the gradient over the Gaussian of the footprint (seeded), and the
// standard error of each entry of the mean (sd / √N).
struct Sampled {
  Vec2 mean = Vec2::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  Vec2 error = Vec2::Zero();
};
Sampled sample(const Displacement& d, double u, double v, const Footprint& fp, int n,
               unsigned seed) {
  const Eigen::Matrix2d L = fp.covariance().llt().matrixL();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z;
  Sampled s;
  std::vector<Vec2> g(static_cast<std::size_t>(n));
  for (auto& x : g) {
    const Vec2 q = Vec2(u, v) + L * Vec2(z(rng), z(rng));
    const BumpSample b = d.eval(q.x(), q.y());
    x = Vec2(b.d_u, b.d_v);
    s.mean += x / n;
  }
  for (const auto& x : g) s.cov += (x - s.mean) * (x - s.mean).transpose() / n;
  s.error = Vec2(std::sqrt(s.cov(0, 0) / n), std::sqrt(s.cov(1, 1) / n));
  return s;
}

}  // namespace

TEST_CASE("Waves: the closed-form moments are those of the gradient over the footprint",
          "[bump][aa]") {
  const auto w = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":12,"fv":7})");
  // A footprint much smaller than a period, one of about a period (tilted), one of many.
  for (const Footprint& fp :
       {Footprint{Vec2(1e-3, 0), Vec2(0, 2e-3)}, Footprint{Vec2(0.05, 0.02), Vec2(-0.03, 0.1)},
        Footprint{Vec2(2.0, 0.3), Vec2(0.1, 1.5)}}) {
    for (const Vec2& q : test::random_points(4, 5)) {
      const GradientMoments m = w->gradient_moments(q.x(), q.y(), fp);
      const Sampled s = sample(*w, q.x(), q.y(), fp, 200000, 11);
      INFO("footprint " << fp.ax.transpose() << " / " << fp.ay.transpose() << " at "
                        << q.transpose());
      CHECK(std::abs(m.mean.x() - s.mean.x()) <= 5 * s.error.x() + 1e-12);
      CHECK(std::abs(m.mean.y() - s.mean.y()) <= 5 * s.error.y() + 1e-12);
      const double scale = s.cov.trace() + 1e-12;
      CHECK((m.cov - s.cov).norm() <= 0.02 * scale);
    }
  }
}

TEST_CASE("The unscented default is exact for a gradient linear over the footprint", "[bump][aa]") {
  // d quadratic: its gradient is linear, so the mean is the gradient at the point and the
  // covariance H Σ Hᵀ, H the (constant) Hessian.
  const auto q = make_formula_displacement(
      [](auto u, auto v) { return 0.3 * u * u - 0.7 * u * v + 0.2 * v * v + 0.1 * u; });
  Eigen::Matrix2d H;
  H << 0.6, -0.7, -0.7, 0.4;
  const Footprint fp{Vec2(0.01, 0.004), Vec2(-0.002, 0.02)};
  for (const Vec2& p : test::random_points(20, 3)) {
    const GradientMoments m = q->gradient_moments(p.x(), p.y(), fp);
    const BumpSample b = q->eval(p.x(), p.y());
    CHECK((m.mean - Vec2(b.d_u, b.d_v)).norm() <= 1e-14);
    CHECK((m.cov - H * fp.covariance() * H.transpose()).norm() <= 1e-15);
  }
  // A point footprint: the gradient, no spread.
  const GradientMoments z = q->gradient_moments(0.4, 0.6, {});
  CHECK(z.cov.norm() == 0);
  CHECK(std::isnan(z.normal_length));
}

TEST_CASE("Noise: moments follow the gradient when small and the stationary field when large",
          "[bump][aa]") {
  const auto nz =
      make_displacement(R"({"type":"noise","amplitude":0.02,"frequency":6,"octaves":3,"seed":4})");
  // Small: within a hundredth of a cell of the top octave the mean is the gradient.
  for (const Vec2& p : test::random_points(10, 8)) {
    const GradientMoments m = nz->gradient_moments(p.x(), p.y(), {Vec2(1e-5, 0), Vec2(0, 1e-5)});
    const BumpSample b = nz->eval(p.x(), p.y());
    CHECK((m.mean - Vec2(b.d_u, b.d_v)).norm() <= 1e-6 * Vec2(b.d_u, b.d_v).norm() + 1e-12);
  }
  // Large (hundreds of cells): no mean, and the gradient's variance over the footprint, which
  // sampling measures, within 15 %.
  const Footprint big{Vec2(60, 0), Vec2(0, 60)};
  const GradientMoments m = nz->gradient_moments(0.3, 0.6, big);
  CHECK(m.mean.norm() == 0);
  const Sampled s = sample(*nz, 0.3, 0.6, big, 100000, 2);
  INFO("model " << m.cov.trace() << ", sampled " << s.cov.trace());
  CHECK(std::abs(m.cov.trace() - s.cov.trace()) <= 0.15 * s.cov.trace());
}

TEST_CASE("Normal maps: the mip moments are the slopes' over the footprint", "[bump][aa]") {
  // A checker of two tilts, ±0.3 in x slope, 1 texel a square: over 16 × 16 texels the
  // slopes average 0 with variance 0.09; over a flat map there is no spread.
  const int n = 64;
  Image map(n, n, 3), flat(n, n, 3);
  const double s = 0.3, c = 1 / std::sqrt(1 + s * s);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double sx = ((i + j) & 1) ? s : -s;  // m = (−s c, 0, c): slope −m_x/m_z = s
      const Vec3 m(-sx * c, 0, c);
      for (int k = 0; k < 3; ++k) {
        map.at(i, j, k) = static_cast<float>(0.5 * m[k] + 0.5);
        flat.at(i, j, k) = k == 2 ? 1.0f : 0.5f;
      }
    }
  const SurfacePtr plane = make_surface(R"({"type":"plane"})");
  const NormalMapDisplacement nm(map, NormalMapConvention::opengl, Wrap::repeat, plane),
      nf(flat, NormalMapConvention::opengl, Wrap::repeat, plane);
  const Footprint fp{Vec2(16.0 / n, 0), Vec2(0, 16.0 / n)};
  const GradientMoments m = nm.gradient_moments(0.5, 0.5, fp);
  INFO("mean " << m.mean.transpose() << ", covariance " << m.cov);
  CHECK(m.mean.norm() <= 1e-3);
  // p_u = (1, 0, 0) on the unit plane: d_u is the x slope (8-bit texels: 1 % allowed).
  CHECK(m.cov(0, 0) == Approx(s * s).epsilon(0.01));
  CHECK(std::abs(m.cov(1, 1)) <= 1e-4);
  CHECK(m.normal_length == Approx(c).epsilon(0.01));  // |E[n']|: the x parts cancel
  const GradientMoments f = nf.gradient_moments(0.5, 0.5, fp);
  CHECK(f.cov.norm() <= 1e-6);
  CHECK(f.normal_length == Approx(1).epsilon(1e-6));
}

TEST_CASE("normal_spread_batch: the spread of the exact normals over the footprint", "[bump][aa]") {
  // Waves on a plane with footprints a tenth of a period: the normals' covariance against
  // sampling the exact normal over the footprint, within 5 %; a point footprint gives the
  // normal itself and no spread.
  const SurfacePtr plane = make_surface(R"({"type":"plane"})");
  const auto w = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":5,"fv":3})");
  const std::vector<Vec2> pts = test::random_points(20, 9);
  std::vector<double> u, v;
  for (const Vec2& p : pts) u.push_back(p.x()), v.push_back(p.y());
  const std::vector<Footprint> fps(pts.size(), Footprint{Vec2(0.02, 0), Vec2(0, 0.03)});
  std::vector<Vec3> normals(pts.size());
  displace_batch(*plane, *w, u, v, NormalMethod::exact, {}, normals);
  std::vector<NormalSpread> out(pts.size());
  normal_spread_batch(*plane, *w, u, v, fps, normals, true, out);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> z;
  const Eigen::Matrix2d L = fps[0].covariance().llt().matrixL();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    Vec3 mean = Vec3::Zero();
    std::vector<Vec3> ns;
    for (int i = 0; i < 20000; ++i) {
      const Vec2 q = pts[k] + L * Vec2(z(rng), z(rng));
      ns.push_back(displaced_normal(*plane, *w, q.x(), q.y(), NormalMethod::exact));
      mean += ns.back() / 20000.0;
    }
    for (const Vec3& x : ns) C += (x - mean) * (x - mean).transpose() / 20000.0;
    const auto& c = out[k].cov;
    Eigen::Matrix3d M;
    M << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
    INFO("point " << k << ": model " << M.trace() << ", sampled " << C.trace());
    CHECK(std::abs(M.trace() - C.trace()) <= 0.05 * C.trace());
    CHECK(out[k].mean.dot(mean.normalized()) >= std::cos(1e-3));
  }
  const std::vector<Footprint> points(pts.size());
  normal_spread_batch(*plane, *w, u, v, points, normals, true, out);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    CHECK((out[k].mean - normals[k]).norm() <= 1e-14);
    for (double x : out[k].cov) CHECK(std::abs(x) <= 1e-15);  // E[g gᵀ] − ḡ ḡᵀ rounds
  }
}

TEST_CASE("displace_spread_batch: one pass, the results of the two calls (bit for bit for exact)",
          "[bump][aa]") {
  // The fused pass shares the surface's and the bump's evaluation (the waves' sines serve the
  // samples and the moments, eval_moments_chunk); any rounding difference from displace_batch
  // followed by normal_spread_batch would show here. 300 points: several chunks and a tail.
  // First-order normals are the spread's own m(g), so the fused pass takes n̄ = m(ḡ) without
  // the correction normals + m(ḡ) − m(g), which is m(ḡ) to rounding: there the mean normals
  // agree to 4 ulp and the covariances to 1e-14 of their scale, the rest bit for bit.
  const SurfacePtr torus = make_surface(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  const std::vector<std::string> bumps = {
      R"({"type":"waves","amplitude":0.01,"fu":20,"fv":13})",
      R"({"type":"scale","factor":0.5,"bump":{"type":"waves","amplitude":0.02,"fu":7,"fv":9}})",
      R"({"type":"sum","terms":[{"type":"waves","amplitude":0.01,"fu":5,"fv":3},
          {"type":"noise","amplitude":0.004,"frequency":6,"octaves":3}]})"};
  const std::vector<Vec2> pts = test::random_points(300, 21);
  std::vector<double> u, v;
  std::vector<Footprint> fps;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> r(-0.01, 0.01);
  for (const Vec2& p : pts)
    u.push_back(p.x()), v.push_back(p.y()),
        fps.push_back(Footprint{Vec2(r(rng), r(rng)), Vec2(r(rng), r(rng))});
  for (const auto& spec : bumps)
    for (const NormalMethod method : {NormalMethod::exact, NormalMethod::first_order})
      for (const bool curvature : {false, true}) {
        INFO(spec << ", method " << static_cast<int>(method) << ", curvature " << curvature);
        const auto bump = make_displacement(spec);
        std::vector<Vec3> p1(u.size()), n1(u.size()), p2(u.size()), n2(u.size());
        std::vector<NormalSpread> s1(u.size()), s2(u.size());
        displace_batch(*torus, *bump, u, v, method, p1, n1);
        normal_spread_batch(*torus, *bump, u, v, fps, n1, curvature, s1);
        displace_spread_batch(*torus, *bump, u, v, method, fps, curvature, p2, n2, s2);
        const bool exact = method == NormalMethod::exact;
        int differ = 0, bitwise = 0;
        double mean_ulps = 0, cov_error = 0;
        for (std::size_t k = 0; k < u.size(); ++k) {
          differ += p1[k] != p2[k] || n1[k] != n2[k] ||
                    !(s1[k].length == s2[k].length ||
                      (std::isnan(s1[k].length) && std::isnan(s2[k].length)));
          bitwise += s1[k].mean != s2[k].mean || s1[k].cov != s2[k].cov;
          mean_ulps = std::max(mean_ulps, (s1[k].mean - s2[k].mean).lpNorm<Eigen::Infinity>() /
                                              std::numeric_limits<double>::epsilon());
          double scale = 0, e = 0;
          for (std::size_t j = 0; j < 6; ++j)
            scale = std::max(scale, std::abs(s1[k].cov[j])),
            e = std::max(e, std::abs(s1[k].cov[j] - s2[k].cov[j]));
          if (scale > 0) cov_error = std::max(cov_error, e / scale);
        }
        CHECK(differ == 0);
        if (exact) CHECK(bitwise == 0);
        // The arrays form: the same values, the means in place of the normals.
        std::vector<Vec3> p3(u.size()), means(u.size());
        std::vector<double> soa[7];
        NormalSpreadArrays arrays;
        for (std::size_t j = 0; j < 7; ++j)
          soa[j].assign(u.size(), -1.0), (j < 6 ? arrays.cov[j] : arrays.length) = soa[j].data();
        displace_spread_batch(*torus, *bump, u, v, method, fps, curvature, p3, means, arrays);
        int differ_arrays = 0;
        for (std::size_t k = 0; k < u.size(); ++k) {
          differ_arrays +=
              p3[k] != p2[k] || means[k] != s2[k].mean ||
              !(soa[6][k] == s2[k].length || (std::isnan(soa[6][k]) && std::isnan(s2[k].length)));
          for (std::size_t j = 0; j < 6; ++j) differ_arrays += soa[j][k] != s2[k].cov[j];
        }
        CHECK(differ_arrays == 0);
        // At the surface's points (a renderer's bump) the arrays form of first-order normals
        // never forms the normals: the same means, spreads and points all the same.
        std::vector<Vec3> p4(u.size()), n4(u.size()), p5(u.size()), means5(u.size());
        std::vector<NormalSpread> s4(u.size());
        displace_spread_batch(*torus, *bump, u, v, method, fps, curvature, p4, n4, s4,
                              PointMode::surface);
        displace_spread_batch(*torus, *bump, u, v, method, fps, curvature, p5, means5, arrays,
                              PointMode::surface);
        int differ_surface = 0;
        for (std::size_t k = 0; k < u.size(); ++k) {
          differ_surface += p4[k] != p5[k] || means5[k] != s4[k].mean || p4[k] == p2[k];
          for (std::size_t j = 0; j < 6; ++j) differ_surface += soa[j][k] != s4[k].cov[j];
        }
        CHECK(differ_surface == 0);
        CHECK(mean_ulps <= 4);
        CHECK(cov_error <= 1e-14);
        // and the spread is not trivially zero: the footprints are a sizeable part of a period
        double trace = 0;
        for (const auto& x : s2) trace += x.cov[0] + x.cov[3] + x.cov[5];
        CHECK(trace > 0);
      }
  {  // the poles of a sphere (θ = πv: v = 0, 1) take the scalar path in both forms
    const SurfacePtr sphere = make_surface(R"({"type":"sphere","radius":1})");
    const auto w = make_displacement(bumps[0]);
    const std::vector<double> pu = {0.1, 0.3, 0.5, 0.7}, pv = {0.0, 1.0, 0.5, 0.0};
    const std::vector<Footprint> pf(4, Footprint{Vec2(0.002, 0), Vec2(0, 0.002)});
    std::vector<Vec3> p1(4), n1(4), p2(4), means(4);
    std::vector<NormalSpread> s1(4);
    std::vector<double> soa[7];
    NormalSpreadArrays arrays;
    for (std::size_t j = 0; j < 7; ++j)
      soa[j].assign(4, -1.0), (j < 6 ? arrays.cov[j] : arrays.length) = soa[j].data();
    displace_spread_batch(*sphere, *w, pu, pv, NormalMethod::first_order, pf, true, p1, n1, s1,
                          PointMode::surface);
    displace_spread_batch(*sphere, *w, pu, pv, NormalMethod::first_order, pf, true, p2, means,
                          arrays, PointMode::surface);
    for (std::size_t k = 0; k < 4; ++k) {
      INFO("point " << k);
      CHECK(p1[k] == p2[k]);
      CHECK(means[k] == s1[k].mean);
      CHECK(std::abs(means[k].norm() - 1) <= 1e-15);
      if (pv[k] == 0 || pv[k] == 1)
        for (std::size_t j = 0; j < 6; ++j) CHECK(soa[j][k] == 0);  // no spread at a pole
    }
  }
  std::vector<Vec3> normals(u.size());
  std::vector<NormalSpread> spreads(u.size());
  const auto w = make_displacement(bumps[0]);
  CHECK_THROWS_AS(
      displace_spread_batch(*torus, *w, u, v, NormalMethod::exact,
                            std::span<const Footprint>(fps).first(3), true, {}, normals, spreads),
      ArgumentError);
  NormalSpreadArrays no_length;
  std::vector<double> c(u.size());
  for (auto& p : no_length.cov) p = c.data();
  CHECK_THROWS_AS(displace_spread_batch(*torus, *w, u, v, NormalMethod::exact, fps, true, {},
                                        normals, no_length),
                  ArgumentError);
  no_length.length = c.data();
  CHECK_THROWS_WITH(displace_spread_batch(*torus, *w, u, v, NormalMethod::exact, fps, true, {},
                                          std::span<Vec3>(normals).first(2), no_length),
                    Catch::Contains("footprints and means must have one size"));
}

TEST_CASE("specular_aa is read from materials and settings, and checked", "[spec][aa]") {
  const std::string base =
      R"({"camera":{"view":[{"translate":[0,0,-4]}]},"objects":[{"surface":{"type":"sphere","radius":1},)";
  const Scene a = make_scene(base + R"("material":{"specular_aa":"toksvig"}}],)" +
                             R"("settings":{"specular_aa":"footprint"}})");
  CHECK(a.world.objects[0].material.specular_aa == SpecularAA::toksvig);
  CHECK(a.settings.specular_aa == SpecularAA::footprint);
  const Scene b = make_scene(base + R"("material":{}}]})");
  CHECK(!b.world.objects[0].material.specular_aa);
  CHECK(b.settings.specular_aa == SpecularAA::none);
  try {
    make_scene(base + R"("material":{"specular_aa":"lean"}}]})");
    FAIL("no error");
  } catch (const SpecError& e) {
    CHECK(std::string(e.what()).find("objects[0].material.specular_aa") != std::string::npos);
    CHECK(std::string(e.what()).find("footprint") != std::string::npos);
  }
}
