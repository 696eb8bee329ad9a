#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

TEST_CASE("Exact normal matches the finite-difference reference within 1e-8 rad", "[normals]") {
  for (const auto& ss : test::surface_specs()) {
    const SurfacePtr s = make_surface(ss.json);
    for (const auto& bs : test::bump_specs()) {
      const DisplacementPtr b = make_displacement(bs.json);
      double worst = 0;
      for (const Vec2& q : test::random_points(50, 31)) {
        const Vec3 e = displaced_normal(*s, *b, q.x(), q.y(), NormalMethod::exact);
        const Vec3 fd = finite_difference_normal(*s, *b, q.x(), q.y());
        worst = std::max(worst, angle_between(e, fd));
      }
      INFO(ss.name << " + " << bs.name << ": worst " << worst << " rad");
      CHECK(worst <= 1e-8);
    }
  }
}

TEST_CASE("Exact normal equals the closed form n − (I − dW)⁻¹ ∇_S d", "[normals]") {
  // Independent of p'_u × p'_v: the shape-operator form derived in bump/normals.hpp.
  for (const auto& ss : test::surface_specs()) {
    const SurfacePtr s = make_surface(ss.json);
    const DisplacementPtr b = make_displacement(test::bump_specs()[0].json);
    for (const Vec2& q : test::random_points(50, 32)) {
      const SurfaceSample x = s->eval(q.x(), q.y());
      const SurfaceFrame f = compute_frame(x);
      const BumpSample d = b->eval(q.x(), q.y());
      Mat2 I, II;
      I << f.E, f.F, f.F, f.G;
      II << f.L, f.M, f.M, f.N;
      const Mat2 S = I.inverse() * II;  // W in the basis (p_u, p_v)
      const Vec2 grad = I.inverse() * Vec2(d.d_u, d.d_v);
      const Vec2 c = (Mat2::Identity() - d.d * S).inverse() * grad;
      const Vec3 closed = (f.n - (c.x() * x.p_u + c.y() * x.p_v)).normalized();
      INFO(ss.name);
      CHECK(angle_between(closed, exact_normal(x, f, d)) < 1e-12);
    }
  }
}

TEST_CASE("Hand derivations: constant d on a sphere, d = a v on a plane", "[normals]") {
  const Sphere sphere(1.3);
  const Constant lift(0.2);
  for (const Vec2& q : test::random_points(50, 33)) {
    const Vec3 n = sphere.frame(q.x(), q.y()).n;
    CHECK(angle_between(displaced_normal(sphere, lift, q.x(), q.y(), NormalMethod::exact), n) <
          1e-14);
    CHECK(angle_between(displaced_normal(sphere, lift, q.x(), q.y(), NormalMethod::first_order),
                        n) < 1e-14);
  }
  const Plane plane;
  const double a = 0.3;
  const auto ramp = make_formula_displacement([a](auto, auto v) { return a * v; });
  const Vec3 truth = Vec3(0, -a, 1).normalized();
  for (const Vec2& q : test::random_points(20, 34)) {
    CHECK(angle_between(displaced_normal(plane, *ramp, q.x(), q.y(), NormalMethod::exact), truth) <
          1e-15);
    CHECK(angle_between(displaced_normal(plane, *ramp, q.x(), q.y(), NormalMethod::first_order),
                        truth) < 1e-15);
    // The course's printed formula: the second term's sign is wrong, so it tilts the other way.
    const Vec3 printed = displaced_normal(plane, *ramp, q.x(), q.y(), NormalMethod::course_printed);
    CHECK(angle_between(printed, Vec3(0, a, 1).normalized()) < 1e-15);
    CHECK(angle_between(printed, truth) > 0.5);
  }
}

TEST_CASE("On the plane, exact and first-order normals are identical", "[normals]") {
  const Plane plane;
  for (const auto& bs : test::bump_specs()) {
    const auto b = make_displacement(bs.json);
    for (const Vec2& q : test::random_points(50, 35)) {
      const SurfaceSample x = plane.eval(q.x(), q.y());
      const SurfaceFrame f = compute_frame(x);
      const BumpSample d = b->eval(q.x(), q.y());
      // n_u = n_v = 0 exactly, so p'_u × p'_v is the first-order cross product itself.
      CHECK(angle_between(exact_normal(x, f, d), first_order_normal(x, f, d)) <= 1e-16);
    }
  }
}

TEST_CASE("Blinn's first-order normal equals Mikkelsen's surface-gradient normal", "[normals]") {
  for (const auto& ss : test::surface_specs()) {
    const SurfacePtr s = make_surface(ss.json);
    for (const auto& bs : test::bump_specs()) {
      const auto b = make_displacement(bs.json);
      for (const Vec2& q : test::random_points(50, 36)) {
        const Vec3 fo = displaced_normal(*s, *b, q.x(), q.y(), NormalMethod::first_order);
        const Vec3 sg = displaced_normal(*s, *b, q.x(), q.y(), NormalMethod::surface_gradient);
        CHECK((fo - sg).norm() <= 1e-14);
      }
    }
  }
}

TEST_CASE("Batch normals equal the scalar path, degenerate points give finite unit normals",
          "[normals][batch]") {
  for (const auto& ss : test::surface_specs()) {
    const SurfacePtr s = make_surface(ss.json);
    const auto b = make_displacement(test::bump_specs()[2].json);
    std::vector<double> u, v;
    for (const Vec2& q : test::random_points(200, 37, 0, 1)) u.push_back(q.x()), v.push_back(q.y());
    for (double e : {0.0, 0.5, 1.0}) u.push_back(e), v.push_back(0), u.push_back(e), v.push_back(1);
    for (NormalMethod m :
         {NormalMethod::exact, NormalMethod::first_order, NormalMethod::surface_gradient,
          NormalMethod::none, NormalMethod::finite_difference}) {
      std::vector<Vec3> pts(u.size()), nrm(u.size());
      displace_batch(*s, *b, u, v, m, pts, nrm);
      for (std::size_t i = 0; i < u.size(); ++i) {
        INFO(ss.name << " " << to_string(m) << " at (" << u[i] << ", " << v[i] << ")");
        REQUIRE(nrm[i].allFinite());
        REQUIRE(pts[i].allFinite());
        CHECK(nrm[i].norm() == Approx(1).epsilon(1e-14));
        // Issue 15.13: on finite-difference and degenerate lanes the batch *calls* the scalar
        // path, so comparing the two there could not fail. Those lanes are checked against
        // computations that share no code with it: the finite-difference oracle against the
        // exact normal (agreement 1e-8 rad, docs/MATH.md §3), a degenerate point against the limit
        // it stands for, extrapolated here from its own interior points (2 g(η) − g(2η) at
        // η = 1e-7 along v, where the library uses 1e-6: the two agree to O(1e-12)).
        const bool degenerate = compute_frame(s->eval(u[i], v[i])).degenerate;
        if (degenerate) {
          const auto g = [&](double eta) -> Vec3 {
            const double vin = v[i] < 0.5 ? v[i] + eta : v[i] - eta;
            REQUIRE(!compute_frame(s->eval(u[i], vin)).degenerate);
            if (m == NormalMethod::none) return s->frame(u[i], vin).n;
            return displaced_normal(*s, *b, u[i], vin,
                                    m == NormalMethod::finite_difference ? NormalMethod::exact : m);
          };
          const Vec3 limit = (2.0 * g(1e-7) - g(2e-7)).normalized();
          // The oracle's own limit comes from stencils 1e-5 wide around points 1e-6 from the
          // pole, whose one-sided differences are good to about 5e-6 rad there (measured).
          CHECK(angle_between(limit, nrm[i]) <=
                (m == NormalMethod::finite_difference ? 2e-5 : 1e-7));
        } else if (m == NormalMethod::finite_difference) {
          CHECK(angle_between(displaced_normal(*s, *b, u[i], v[i], NormalMethod::exact), nrm[i]) <=
                1e-7);
        } else {
          // Analytic lanes: the batch's vectorized kernels (SLEEF sin/cos, SoA loops) against
          // the scalar path (libm, one point at a time).
          const Vec3 scalar = displaced_normal(*s, *b, u[i], v[i], m);
          CHECK(angle_between(scalar, nrm[i]) <= 1e-13);
        }
        const Vec3 p =
            m == NormalMethod::none ? s->eval(u[i], v[i]).p : displaced_point(*s, *b, u[i], v[i]);
        CHECK((p - pts[i]).norm() <= 1e-14 * (1 + p.norm()));
      }
    }
  }
}

TEST_CASE("Displaced normals at poles and apex are the interior limits", "[normals][degenerate]") {
  // d = a cos(2πv) is a smooth function on the sphere (2z² − 1 in terms of z = −cos πv), so
  // the displaced sphere is smooth at the poles and its normal there is ∓z by symmetry. (A
  // bump that varies with u at v = 0 tears the surface at the pole: no limit exists there.)
  const auto b = make_formula_displacement([](auto, auto v) {
    using std::cos;
    return 0.05 * cos(kTwoPi * v);
  });
  for (const SurfacePtr& s :
       {SurfacePtr(std::make_shared<Sphere>(1.0)), SurfacePtr(std::make_shared<Cone>(1.0, 1.5))}) {
    for (double u : {0.0, 0.3, 0.9}) {
      for (double v : {0.0, 1.0}) {
        if (s->type() == "cone" && v == 0.0) continue;  // the cone's base rim is regular
        for (NormalMethod m :
             {NormalMethod::exact, NormalMethod::first_order, NormalMethod::finite_difference}) {
          const Vec3 n = displaced_normal(*s, *b, u, v, m);
          INFO(s->type() << " " << to_string(m) << " at (" << u << ", " << v << ")");
          REQUIRE(n.allFinite());
          CHECK(n.norm() == Approx(1).epsilon(1e-14));
          const double vin = v == 0 ? 1e-4 : 1 - 1e-4;  // continuous with the interior along v
          CHECK(angle_between(n, displaced_normal(*s, *b, u, vin, m)) < 1e-3);
          if (s->type() == "sphere") CHECK(angle_between(n, Vec3(0, 0, v == 0 ? -1 : 1)) < 1e-9);
        }
        const Vec3 e = displaced_normal(*s, *b, u, v, NormalMethod::exact);
        CHECK(angle_between(e, displaced_normal(*s, *b, u, v, NormalMethod::finite_difference)) <
              1e-8);
      }
    }
  }
}

TEST_CASE("The error bound is anisotropic and vanishes where the math says", "[normals][bound]") {
  const Cylinder cyl(0.7, 2);
  // A bump sloping only along the axis (v): W ∇_S d = 0, first-order is exact.
  const auto along_axis = make_formula_displacement([](auto, auto v) {
    using std::sin;
    return 0.05 * sin(6.0 * v);
  });
  // The same profile around the circumference (u): W ∇_S d ≠ 0.
  const auto around = make_formula_displacement([](auto u, auto) {
    using std::sin;
    return 0.05 * sin(6.0 * u);
  });
  for (const Vec2& q : test::random_points(50, 38)) {
    const double ea =
        angle_between(displaced_normal(cyl, *along_axis, q.x(), q.y(), NormalMethod::first_order),
                      displaced_normal(cyl, *along_axis, q.x(), q.y(), NormalMethod::exact));
    CHECK(ea < 1e-15);
    CHECK(first_order_error_bound(cyl, *along_axis, q.x(), q.y()) < 1e-14);
    const double bound = first_order_error_bound(cyl, *around, q.x(), q.y());
    const double err =
        angle_between(displaced_normal(cyl, *around, q.x(), q.y(), NormalMethod::first_order),
                      displaced_normal(cyl, *around, q.x(), q.y(), NormalMethod::exact));
    CHECK(bound >= err);
    if (err > 1e-12) CHECK(bound <= 1.01 * err);
  }
  // Where ∇d = 0 (the top of a gaussian) the first-order normal is exact.
  const Sphere sphere(1);
  const Gaussian g(0.1, 0.5, 0.5, 0.1);
  CHECK(first_order_error_bound(sphere, g, 0.5, 0.5) < 1e-14);
}

TEST_CASE("Method names round-trip and unknown names are refused", "[normals]") {
  for (NormalMethod m :
       {NormalMethod::exact, NormalMethod::first_order, NormalMethod::surface_gradient,
        NormalMethod::finite_difference, NormalMethod::none, NormalMethod::course_printed})
    CHECK(parse_normal_method(to_string(m)) == m);
  CHECK_THROWS_WITH(parse_normal_method("blinn"), Catch::Contains("unknown normal method 'blinn'"));
}

TEST_CASE("Batch functions refuse NaN and infinite parameters, naming the first",
          "[normals][batch][issue15]") {
  // Issue 15.2, in C++: a NaN gave the normal (0, 0, 1) and the bound π without a word.
  const SurfacePtr s = make_surface(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  const auto b = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":3,"fv":2})");
  std::vector<double> u = {0.1, 0.2, NAN, 0.4}, v = {0.1, 0.2, 0.3, INFINITY};
  std::vector<Vec3> n(4);
  std::vector<double> bound(4);
  CHECK_THROWS_WITH(displace_batch(*s, *b, u, v, NormalMethod::exact, {}, n),
                    Catch::Contains("(u, v)[2] = (nan, 0.3"));
  CHECK_THROWS_WITH(first_order_error_bound_batch(*s, *b, u, v, bound),
                    Catch::Contains("(u, v)[2]"));
  u[2] = 0.3;
  CHECK_THROWS_WITH(displace_batch(*s, *b, u, v, NormalMethod::exact, {}, n),
                    Catch::Contains("(u, v)[3] = (0.4") && Catch::Contains("inf"));
  v[3] = 0.4;
  CHECK_NOTHROW(displace_batch(*s, *b, u, v, NormalMethod::exact, {}, n));
}

TEST_CASE("The finiteness check finds a lone NaN or infinity at every position",
          "[normals][batch][issue20]") {
  // The check sums x − x in eight lanes (issue 20); a bad value in any lane, in the vectorized
  // blocks or the tail, in u or in v, must still be refused and named.
  const SurfacePtr s = make_surface(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  const auto b = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":3,"fv":2})");
  const std::size_t n = 37;
  std::vector<Vec3> out(n);
  for (const double bad : {NAN, INFINITY, -INFINITY})
    for (std::size_t k = 0; k < n; ++k)
      for (const bool in_u : {true, false}) {
        std::vector<double> u(n, 0.25), v(n, 0.5);
        (in_u ? u : v)[k] = bad;
        CHECK_THROWS_WITH(displace_batch(*s, *b, u, v, NormalMethod::exact, {}, out),
                          Catch::Contains("(u, v)[" + std::to_string(k) + "]"));
      }
  std::vector<double> u(n, 1e300), v(n, -1e300);  // huge but finite: accepted
  CHECK_NOTHROW(displace_batch(*s, *b, u, v, NormalMethod::exact, {}, out));
}

TEST_CASE("The finiteness check of a large batch runs in pieces and misses none",
          "[normals][batch][issue20]") {
  // From 2^16 points on, the check is split into pieces on the call's threads: a lone NaN in
  // the first piece, a middle one, the last (a partial piece) or on a piece boundary is refused
  // and named, on 1, 2 and 3 threads, by every batch that checks.
  const SurfacePtr s = make_surface(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  const auto b = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":3,"fv":2})");
  const std::size_t n = 5 * (std::size_t{1} << 16) + 123;
  std::vector<double> u(n, 0.25), v(n, 0.5), bound(n);
  std::vector<Vec3> out(n);
  for (const std::size_t k : {std::size_t{7}, std::size_t{1} << 16, (std::size_t{3} << 16) - 1,
                              (std::size_t{3} << 16) + 4, n - 1})
    for (const int threads : {1, 2, 3}) {
      (k % 2 ? u : v)[k] = NAN;
      const std::string named = "(u, v)[" + std::to_string(k) + "]";
      CHECK_THROWS_WITH(displace_batch(*s, *b, u, v, NormalMethod::exact, {}, out,
                                       PointMode::displaced, {threads}),
                        Catch::Contains(named));
      CHECK_THROWS_WITH(first_order_error_bound_batch(*s, *b, u, v, bound, {threads}),
                        Catch::Contains(named));
      (k % 2 ? u : v)[k] = 0.3;
    }
  CHECK_NOTHROW(
      displace_batch(*s, *b, u, v, NormalMethod::exact, {}, out, PointMode::displaced, {2}));
}

TEST_CASE("A multi-face batch names a refused value by its index in u and v, not in its run",
          "[normals][batch][issue20]") {
  // Points of a subdivision cube in runs of one face each: the value refused at 150 lies in a
  // run that starts later (its run's own check would name it 0).
  const SurfaceSet cube =
      make_surface_set(R"({"type":"subdivision","mesh":")" WRINKLE_TEST_DATA R"(/cube.obj"})");
  const DisplacementPtr b = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":3,"fv":2})");
  const std::size_t n = 200;
  std::vector<int> faces(n);
  std::vector<double> u(n), v(n), bound(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.004 * static_cast<double>(i);
    faces[i] = static_cast<int>(i / 37 % 6), u[i] = 0.1 + t, v[i] = 0.9 - t;
  }
  v[150] = INFINITY;
  std::vector<Vec3> out(n);
  CHECK_THROWS_WITH(displace_batch(cube, b, faces, u, v, NormalMethod::exact, {}, out),
                    Catch::Contains("(u, v)[150]"));
  CHECK_THROWS_WITH(first_order_error_bound_batch(cube, b, faces, u, v, bound),
                    Catch::Contains("(u, v)[150]"));
  v[150] = 0.5;
  CHECK_NOTHROW(displace_batch(cube, b, faces, u, v, NormalMethod::exact, {}, out));
}

TEST_CASE("A batch large enough to stream its outputs gives the bits of small batches",
          "[normals][batch][issue20]") {
  // From batch::kStreamBytes of output on, displace_batch writes around the caches (issue 20).
  // 1.5 M points of a sphere, a few at its poles (degenerate: the scalar path then rewrites a
  // streamed line), against the same points in batches of 10,000 (ordinary stores), on 2 threads.
  const SurfacePtr s = make_surface(R"({"type":"sphere","radius":1})");
  const auto b = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":3,"fv":2})");
  constexpr std::size_t n = 1'500'000;
  static_assert(n * sizeof(Vec3) >= std::size_t{32} << 20, "batch::kStreamBytes, 32 MiB");
  std::vector<double> u(n), v(n);
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> U(0, 1);
  for (std::size_t i = 0; i < n; ++i) u[i] = U(rng), v[i] = i % 99'991 == 0 ? 0.0 : U(rng);
  std::vector<Vec3> normals(n), points(n), n2(n), p2(n);
  displace_batch(*s, *b, u, v, NormalMethod::exact, points, normals, PointMode::displaced, {2});
  for (std::size_t start = 0; start < n; start += 10'000) {
    const std::size_t m = std::min<std::size_t>(10'000, n - start);
    displace_batch(*s, *b, std::span(u).subspan(start, m), std::span(v).subspan(start, m),
                   NormalMethod::exact, std::span(p2).subspan(start, m),
                   std::span(n2).subspan(start, m), PointMode::displaced, {2});
  }
  std::size_t differ = 0;
  for (std::size_t i = 0; i < n; ++i) differ += !(normals[i] == n2[i] && points[i] == p2[i]);
  CHECK(differ == 0);
  CHECK(normals[0].allFinite());
}
