// Parallel batches (issue 18's export speed, issue 20): every parallel call gives the same bits
// at any thread count, on inputs that span many pieces.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include <catch2/catch.hpp>
#include <omp.h>
#include <sched.h>

#include "../../src/core/detail/placement.hpp"
#include "test_common.hpp"

using namespace wrinkle;

namespace {
std::string data(const std::string& f) { return std::string(WRINKLE_TEST_DATA) + "/" + f; }

// Restores the default thread count when a test ends, however it ends.
struct Threads {
  explicit Threads(int n) { set_default_threads(n); }
  ~Threads() { set_default_threads(0); }
};

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}
}  // namespace

TEST_CASE("thread_count: a request, the process default, else every hardware thread",
          "[parallel]") {
  CHECK(thread_count(5) == 5);
  {
    const Threads t(3);
    CHECK(thread_count() == 3);
    CHECK(thread_count(2) == 2);
  }
  CHECK(thread_count() >= 1);
}

TEST_CASE("Batches give the same bits on 1, 2 and 3 threads", "[parallel]") {
  // Points on random faces in runs of random length, so that runs and pieces (4096 points)
  // cut each other everywhere; the mesh path takes chunks of mixed faces.
  const std::string waves = R"({"type":"waves","amplitude":0.02,"fu":5,"fv":3})";
  const DisplacementPtr bump = make_displacement(waves);
  const std::vector<SurfaceSet> sets = {
      make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})"),
      make_surface_set(R"({"type":"subdivision","mesh":")" + data("cube.obj") + "\"}"),
      mesh_surface_set(tessellate(make_surface_set(R"({"type":"sphere","radius":1})"), {}).mesh,
                       "sphere", true),
  };
  std::mt19937 rng(18);
  for (const SurfaceSet& s : sets) {
    std::vector<int> faces;
    std::vector<double> u, v;
    std::uniform_int_distribution<int> face(0, s.face_count() - 1), run(1, 3000);
    while (u.size() < 30000) {
      const int f = face(rng), n = run(rng);
      const Domain d = s.face(f).domain();
      std::uniform_real_distribution<double> a(0, 1);
      for (int k = 0; k < n; ++k) {
        Vec2 p(d.u0 + a(rng) * d.u_extent(), d.v0 + a(rng) * d.v_extent());
        p = s.clamp_to_face(f, p);
        faces.push_back(f), u.push_back(p.x()), v.push_back(p.y());
      }
    }
    const auto run_at = [&](int threads) {
      const Threads t(threads);
      std::vector<Vec3> p(u.size()), n(u.size());
      std::vector<double> bound(u.size());
      displace_batch(s, bump, faces, u, v, NormalMethod::exact, p, n);
      first_order_error_bound_batch(s, bump, faces, u, v, bound);
      return std::make_tuple(p, n, bound);
    };
    const auto [p1, n1, b1] = run_at(1);
    for (const int threads : {2, 3}) {
      const auto [p, n, b] = run_at(threads);
      CHECK(same_bits(p, p1));
      CHECK(same_bits(n, n1));
      CHECK(same_bits(b, b1));
    }
  }
}

TEST_CASE("Tessellation, MikkTSpace and atlas bakes give the same bits on 1, 2 and 3 threads",
          "[parallel][slow]") {
  const SurfaceSet s =
      make_surface_set(R"({"type":"subdivision","mesh":")" + data("cube.obj") + "\"}");
  const DisplacementPtr bump =
      make_displacement(R"({"type":"waves","amplitude":0.02,"fu":2,"fv":3})");
  struct Result {
    Tessellation t;
    AtlasBake bake;
  };
  const auto run_at = [&](int threads) {
    const Threads scope(threads);
    TessellateOptions o;
    o.resolution = 40;  // 9,600 triangles: several pieces of every loop
    Result r;
    r.t = tessellate(s, o);
    r.t.mesh.corner_tangents = mikktspace_tangents(r.t.mesh);
    AtlasBakeOptions b;
    b.size = 512;  // 32 bands of rows
    b.keep_samples = true;
    r.bake = bake_atlas(s, bump, r.t, b);
    return r;
  };
  const Result one = run_at(1);
  REQUIRE(one.bake.covered > 10000);
  for (const int threads : {2, 3}) {
    const Result r = run_at(threads);
    CHECK(same_bits(r.t.mesh.positions, one.t.mesh.positions));
    CHECK(same_bits(r.t.mesh.normals, one.t.mesh.normals));
    CHECK(same_bits(r.t.mesh.uvs, one.t.mesh.uvs));
    CHECK(r.t.mesh.triangles == one.t.mesh.triangles);
    CHECK(same_bits(r.t.mesh.corner_tangents, one.t.mesh.corner_tangents));
    const Image &a = r.bake.map, &b = one.bake.map;
    CHECK(std::memcmp(a.data(), b.data(),
                      sizeof(float) * static_cast<std::size_t>(a.width() * a.height() * 3)) == 0);
    CHECK(r.bake.covered == one.bake.covered);
    CHECK(r.bake.dilated == one.bake.dilated);
    CHECK(r.bake.texel == one.bake.texel);
    CHECK(same_bits(r.bake.normal, one.bake.normal));
  }
}

TEST_CASE("A fork()ed child runs parallel calls on one thread, with the parent's bits",
          "[parallel]") {
  // libgomp's pool does not survive fork(): before thread_count returned 1 in a child, the
  // child's first parallel region after the parent's waited forever (a forked test writer hung).
  const Threads t(2);
  Image img(400, 300, 4);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> U(0, 1);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      for (int c = 0; c < 4; ++c) img.at(x, y, c) = U(rng);
  const std::vector<unsigned char> parent = encode_png(img, 8, "parent");  // the pool now exists
  const char c = test::in_child([&] {  // a hang fails the test (SIGALRM), not the suite
    const int one = thread_count(4);
    const std::vector<unsigned char> child = encode_png(img, 8, "child");
    return one == 1 && child == parent ? 'y' : 'n';
  });
  CHECK(c == 'y');
  CHECK(thread_count() == 2);  // the parent is unchanged
}

namespace {
// A bump that records the largest OpenMP team its chunks ran in.
struct TeamProbe : Displacement {
  mutable std::atomic<int> team{0};
  BumpSample eval(double u, double v) const override {
    return {0.01 * std::sin(u) * std::cos(v), 0.01 * std::cos(u) * std::cos(v),
            -0.01 * std::sin(u) * std::sin(v)};
  }
  void eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const override {
    int seen = team.load();
    while (omp_get_num_threads() > seen &&
           !team.compare_exchange_weak(seen, omp_get_num_threads())) {
    }
    Displacement::eval_chunk(u, v, n, out);
  }
  std::string type() const override { return "probe"; }
};
}  // namespace

TEST_CASE("BatchSettings and options' threads choose the threads of one call", "[parallel]") {
  const Threads t(3);  // the process default, which a call's settings override
  const SurfaceSet torus =
      make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  const std::size_t n = 200000;  // 48 pieces
  std::vector<double> u(n), v(n);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(0, 1);
  for (std::size_t i = 0; i < n; ++i) u[i] = U(rng), v[i] = U(rng);
  std::vector<Vec3> p(n), normals(n), reference(n);
  const auto probe = std::make_shared<TeamProbe>();
  const auto run = [&](int threads) {
    probe->team = 0;
    displace_batch(torus, probe, {}, u, v, NormalMethod::exact, p, normals, PointMode::displaced,
                   BatchSettings{threads});
    return probe->team.load();
  };
  CHECK(run(1) == 1);
  reference = normals;
  CHECK(run(2) == 2);
  CHECK(same_bits(normals, reference));
  CHECK(run(0) == 3);  // 0: the process default
  CHECK(same_bits(normals, reference));
  // An options struct's field: a bake on one thread and on two, the same map.
  BakeOptions bo;
  bo.width = bo.height = 300;
  bo.threads = 1;
  probe->team = 0;
  const Image one = bake_normal_map(torus.face(0), probe, bo);
  CHECK(probe->team.load() == 1);
  bo.threads = 2;
  probe->team = 0;
  const Image two = bake_normal_map(torus.face(0), probe, bo);
  CHECK(probe->team.load() == 2);
  CHECK(std::memcmp(one.data(), two.data(), 300 * 300 * 3 * sizeof(float)) == 0);
}

TEST_CASE("A thread count outside 0 to 4096 is refused before anything is written", "[parallel]") {
  const SurfaceSet torus =
      make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  const DisplacementPtr waves =
      make_displacement(R"({"type":"waves","amplitude":0.01,"fu":8,"fv":4})");
  std::vector<double> u(1000, 0.25), v(1000, 0.5);
  const Vec3 mark(7, 7, 7);
  std::vector<Vec3> p(1000, mark), n(1000, mark);
  for (const int bad : {-1, 4097}) {
    INFO("threads " << bad);
    const auto refused = [&](auto&& call, const std::string& field) {
      try {
        call();
      } catch (const ArgumentError& e) {
        const std::string what = e.what();
        return what.rfind(field + ": must be from 0", 0) == 0 &&
               what.find("got " + std::to_string(bad)) != std::string::npos;
      }
      return false;
    };
    CHECK(refused(
        [&] {
          displace_batch(torus, waves, {}, u, v, NormalMethod::exact, p, n, PointMode::displaced,
                         BatchSettings{bad});
        },
        "threads"));
    CHECK(std::all_of(p.begin(), p.end(), [&](const Vec3& x) { return x == mark; }));
    CHECK(std::all_of(n.begin(), n.end(), [&](const Vec3& x) { return x == mark; }));
    TessellateOptions to;
    to.threads = bad;
    CHECK(refused([&] { tessellate(torus, to); }, "threads"));
    CHECK(refused([&] { set_default_threads(bad); }, "set_default_threads"));
    CHECK(refused([&] { thread_count(bad); }, "threads"));
    RenderObject ob;
    ob.surface = torus;
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.threads = bad;
    CHECK(refused([&] { render({ob}, Mat4::Identity(), Mat4::Identity(), {}, rs); },
                  "render: settings.threads"));
  }
  CHECK(thread_count() >= 1);  // the default survived the refused set_default_threads
}

TEST_CASE("A loop takes no more threads than it has items", "[parallel]") {
  // Two 64-pixel tiles, asked for 64 threads: the tiles' loop (the only one here with more than
  // one item) runs on a team of 2, which the bump's chunks see.
  const auto probe = std::make_shared<TeamProbe>();
  RenderObject ob;
  ob.surface = make_surface_set(R"({"type":"plane"})");
  ob.bump = probe;
  ob.material.bump_method = NormalMethod::exact;
  ob.model = translate(Vec3(-0.5, -0.5, 0));
  RenderSettings rs;
  rs.width = 128, rs.height = 64;
  rs.threads = 64;
  const Mat4 view = translate(Vec3(0, 0, -1.2)), proj = perspective(60, 2, 0.5, 10);
  render({ob}, view, proj, {}, rs);
  CHECK(probe->team.load() == 2);
}

TEST_CASE("place_thread: a larger loop's threads move once and keep their allowed CPUs",
          "[parallel][issue20]") {
  cpu_set_t before;
  CPU_ZERO(&before);
  REQUIRE(sched_getaffinity(0, sizeof before, &before) == 0);
  // Larger than any loop before: placement_home gives the index of the caller's CPU, once.
  const int home = detail::placement_home(1000);
  if (CPU_COUNT(&before) < 2 || omp_get_proc_bind() != omp_proc_bind_false) {
    CHECK(home == -1);
    return;
  }
  REQUIRE(home >= 0);
  CHECK(home < CPU_COUNT(&before));
  CHECK(detail::placement_home(1000) == -1);
  CHECK(detail::placement_home(2) == -1);
  std::atomic<int> entered{0};
  bool kept[2] = {false, false};
  auto run = [&](int i) {
    detail::place_thread(home, 2, entered);
    cpu_set_t now;
    CPU_ZERO(&now);
    kept[i] = sched_getaffinity(0, sizeof now, &now) == 0 && CPU_EQUAL(&now, &before);
  };
  std::thread a(run, 0), b(run, 1);
  a.join(), b.join();
  CHECK(entered.load() == 2);
  CHECK(kept[0]);
  CHECK(kept[1]);
}
