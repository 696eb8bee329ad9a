// Normal-map conventions, after Khronos's NormalTangentTest and NormalTangentMirrorTest
// (issue 17, point 5): a hemisphere of real geometry and a flat quad normal-mapped with the
// hemisphere's normals, UVs plain and mirrored, rendered alike; the highlight and the reflected
// horizon are found in each image and turned back into the normal that made them. The pairs
// agree within 1°; a flipped green channel or a wrong bitangent sign is caught.
#include <cmath>

#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

namespace {

constexpr int kW = 600, kH = 600;
constexpr double kHalf = 1.2;  // world units from the image center to its edge

// Nearly orthographic: the eye 400 away on +z looking at the origin (up +y), so that every
// pixel sees along −z to within 0.2°.
Mat4 view() { return look_at(Vec3(0, 0, 400), Vec3(0, 0, 0), Vec3(0, 1, 0)); }
Mat4 projection() { return perspective(2 * std::atan(kHalf / 400) * 180 / kPi, 1.0, 390, 410); }
// Window point (x, y) (pixel centers at k + ½) to the world's (x, y).
Vec2 world_of(double px, double py) {
  return Vec2((px / kW * 2 - 1) * kHalf, (py / kH * 2 - 1) * kHalf);
}
// The unit hemisphere's normal over (x, y).
Vec3 hemisphere_normal(const Vec2& p) {
  return Vec3(p.x(), p.y(), std::sqrt(std::max(0.0, 1 - p.squaredNorm())));
}

// The hemisphere's normals over [−1, 1]² in the quad's tangent frame (T = +x, B = +y), encoded
// ½ m + ½ in float (no quantization), flat outside the disc.
Image hemisphere_map(int n) {
  Image img(n, n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 p(-1 + 2 * (i + 0.5) / n, -1 + 2 * (j + 0.5) / n);
      const Vec3 m = p.norm() < 1 ? hemisphere_normal(p) : Vec3(0, 0, 1);
      for (int c = 0; c < 3; ++c) img.at(i, j, c) = static_cast<float>(0.5 * m[c] + 0.5);
    }
  return img;
}

// The square [−1, 1]² in z = 0 as two triangles with normals +z and UVs (x + 1)/2, (y + 1)/2,
// or mirrored in u; MikkTSpace tangents, optionally with the bitangent sign negated.
SurfaceSet quad(bool mirrored, bool wrong_sign) {
  TriangleMesh m;
  m.positions = {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)};
  m.normals.assign(4, Vec3(0, 0, 1));
  for (const Vec3& p : m.positions)
    m.uvs.emplace_back(mirrored ? (1 - p.x()) / 2 : (p.x() + 1) / 2, (p.y() + 1) / 2);
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.corner_tangents = mikktspace_tangents(m);
  if (wrong_sign)
    for (auto& t : m.corner_tangents) t.w() = -t.w();
  return mesh_surface_set(std::move(m), "quad", true);
}

// What is measured in one rendering setup.
struct Probe {
  Vec3 highlight;                 // the normal at the highlight's centroid
  Vec3 horizon_row, horizon_col;  // the normals where the reflected horizon crosses the axes
};

double degrees(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / kPi;
}

// Renders object `ob` twice (a sharp highlight; then a mirror of an environment whose horizon
// is the plane r · a = 0) and measures both.
Probe probe(RenderObject ob) {
  RenderSettings st;
  st.width = kW, st.height = kH;
  st.ambient = 0;
  st.clear = Vec4(0, 0, 0, 1);
  st.target = RenderTarget::float32;
  Probe out;
  {
    World w;
    ob.material.albedo = Vec3::Zero();
    ob.material.specular = 1;
    ob.material.shininess = 4000;
    w.objects.push_back(ob);
    w.lights.push_back(Light{Vec3(0.35, 0.25, 1).normalized(), Vec3(1, 1, 1), true});
    const Image img = render(w, view(), projection(), st);
    // Inside r < 0.9 only: at the disc's rim the map's texels blend the hemisphere's
    // horizontal normals with the flat ones outside, and some of those blends face H too.
    const auto inside = [](int x, int y) { return world_of(x + 0.5, y + 0.5).norm() < 0.9; };
    double peak = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        if (inside(x, y)) peak = std::max(peak, static_cast<double>(img.at(x, y, 0)));
    REQUIRE(peak > 0.5);
    Vec2 c = Vec2::Zero();
    double sum = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        if (const double v = img.at(x, y, 0); inside(x, y) && v > 0.5 * peak)
          c += v * world_of(x + 0.5, y + 0.5), sum += v;
    out.highlight = hemisphere_normal(c / sum);
  }
  {
    // White where r · a > 0, black below: a tilted horizon.
    const Vec3 a = Vec3(0.6, -0.4, 0.7).normalized();
    Image env(1024, 512, 3);
    for (int t = 0; t < 512; ++t)
      for (int s = 0; s < 1024; ++s) {
        const float v =
            lat_long_direction((s + 0.5) / 1024, (t + 0.5) / 512).dot(a) > 0 ? 1.f : 0.f;
        for (int k = 0; k < 3; ++k) env.at(s, t, k) = v;
      }
    World w;
    w.environment = std::make_shared<LatLongMap>(env);
    ob.material.albedo = Vec3::Zero();
    ob.material.specular = 0;
    ob.material.reflection = Reflection::environment;
    ob.material.reflectivity = 1;
    w.objects.push_back(ob);
    const Image img = render(w, view(), projection(), st);
    // From the center outwards along −x (the row) and +y (the column) to the first crossing
    // of ½, interpolated between the pixels.
    const auto crossing = [&](int dx, int dy) {
      int x = kW / 2, y = kH / 2;
      double prev = img.at(x, y, 0);
      for (int k = 1; k < kW / 2; ++k) {
        const double v = img.at(x + k * dx, y + k * dy, 0);
        if ((prev - 0.5) * (v - 0.5) <= 0 && prev != v) {
          const double f = k - 1 + (prev - 0.5) / (prev - v);
          return hemisphere_normal(world_of(x + 0.5 + f * dx, y + 0.5 + f * dy));
        }
        prev = v;
      }
      FAIL("no horizon crossing");
      return Vec3(0, 0, 0);
    };
    out.horizon_row = crossing(-1, 0);
    out.horizon_col = crossing(0, 1);
  }
  return out;
}

RenderObject sphere_object() {
  RenderObject ob;
  ob.surface = make_surface_set(R"({"type": "sphere", "radius": 1})");
  ob.resolution = 64;
  return ob;
}

RenderObject mapped_quad(bool mirrored, bool wrong_sign, NormalMapConvention convention) {
  RenderObject ob;
  ob.surface = quad(mirrored, wrong_sign);
  ob.resolution = 1;
  NormalMapLookup lookup;
  lookup.sampler.wrap_s = lookup.sampler.wrap_t = Wrap::clamp_to_edge;
  ob.bump = std::make_shared<NormalMapDisplacement>(std::make_shared<Texture>(hemisphere_map(512)),
                                                    convention, lookup, nullptr);
  return ob;
}

}  // namespace

TEST_CASE(
    "Normal-mapped quads show the hemisphere's highlight and horizon within 1°, plain and "
    "mirrored UVs, and a flipped green or a wrong sign is caught",
    "[conventions][issue17][slow]") {
  const Probe sphere = probe(sphere_object());
  // The sphere against the analytic answers: the highlight where n = H, the horizons where
  // the mirror direction 2 n_z n − z meets the plane r · a = 0 (found by bisection).
  const Vec3 H = (Vec3(0.35, 0.25, 1).normalized() + Vec3(0, 0, 1)).normalized();
  CHECK(degrees(sphere.highlight, H) < 0.5);
  const Vec3 a = Vec3(0.6, -0.4, 0.7).normalized();
  const auto solve = [&](const Vec3& axis) {  // n = cos θ z + sin θ axis, θ in (0, π/2)
    const auto f = [&](double th) {
      const Vec3 n = std::cos(th) * Vec3::UnitZ() + std::sin(th) * axis;
      return (2 * n.z() * n - Vec3::UnitZ()).dot(a);
    };
    double lo = 0, hi = kPi / 2 - 1e-9;
    REQUIRE(f(lo) * f(hi) < 0);
    for (int k = 0; k < 100; ++k) {
      const double mid = (lo + hi) / 2;
      (f(lo) * f(mid) <= 0 ? hi : lo) = mid;
    }
    return Vec3(std::cos(lo) * Vec3::UnitZ() + std::sin(lo) * axis);
  };
  CHECK(degrees(sphere.horizon_row, solve(-Vec3::UnitX())) < 0.5);
  CHECK(degrees(sphere.horizon_col, solve(Vec3::UnitY())) < 0.5);
  for (const bool mirrored : {false, true}) {
    INFO((mirrored ? "mirrored UVs" : "plain UVs"));
    const Probe q = probe(mapped_quad(mirrored, false, NormalMapConvention::opengl));
    const double dh = degrees(q.highlight, sphere.highlight),
                 dr = degrees(q.horizon_row, sphere.horizon_row),
                 dc = degrees(q.horizon_col, sphere.horizon_col);
    INFO("highlight " << dh << "°, horizon on the row " << dr << "°, on the column " << dc << "°");
    CHECK(dh < 1);
    CHECK(dr < 1);
    CHECK(dc < 1);
    // A DirectX-green decode and a negated bitangent sign both mirror n_y: caught.
    const Probe green = probe(mapped_quad(mirrored, false, NormalMapConvention::directx));
    const Probe sign = probe(mapped_quad(mirrored, true, NormalMapConvention::opengl));
    CHECK(degrees(green.highlight, sphere.highlight) > 5);
    CHECK(degrees(sign.highlight, sphere.highlight) > 5);
    CHECK(degrees(green.horizon_col, sphere.horizon_col) > 5);
  }
}
