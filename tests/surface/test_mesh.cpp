// Triangle meshes as surfaces (issue 17, point 2): linear p, shading normals with exact
// derivatives, texture coordinates, OBJ corners, and the exact displaced normal of p + d n.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <tuple>

#include <catch2/catch.hpp>
#include <unistd.h>

#include "test_common.hpp"

using namespace wrinkle;

namespace {

// A UV sphere of n × m quads as an OBJ with positions, normals (the sphere's) and UVs, written
// to a temporary file; removed with the object.
struct SphereObj {
  std::string path;
  SphereObj(int n, int m, bool normals = true, bool uvs = true) {
    path = (std::filesystem::temp_directory_path() /
            ("wrinkle_mesh_" + std::to_string(::getpid()) + "_" + std::to_string(n) + "_" +
             std::to_string(normals) + std::to_string(uvs) + ".obj"))
               .string();
    std::ofstream f(path);
    f.precision(17);
    for (int j = 0; j <= m; ++j)
      for (int i = 0; i <= n; ++i) {
        const double th = kPi * (0.1 + 0.8 * j / m), ph = 2 * kPi * i / n;
        const Vec3 p(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        f << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << "\n";
        if (normals) f << "vn " << p.x() << ' ' << p.y() << ' ' << p.z() << "\n";
        if (uvs)
          f << "vt " << static_cast<double>(i) / n << ' ' << 1 - static_cast<double>(j) / m << "\n";
      }
    const auto corner = [&](int i, int j) {
      const std::string k = std::to_string(j * (n + 1) + i + 1);
      return k + "/" + (uvs ? k : "") + (normals ? "/" + k : "");
    };
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < n; ++i)
        f << "f " << corner(i, j) << ' ' << corner(i, j + 1) << ' ' << corner(i + 1, j + 1) << ' '
          << corner(i + 1, j) << "\n";
  }
  ~SphereObj() { std::filesystem::remove(path); }
  std::string spec() const { return R"({"type":"mesh","path":")" + path + "\"}"; }
};

}  // namespace

TEST_CASE("A mesh face is its triangle: p linear in the barycentric (u, v), UVs alike",
          "[mesh][issue17]") {
  const SphereObj obj(6, 4);
  const TriangleMesh m = read_triangle_mesh(obj.path);
  // 6 × 4 quads, each two triangles of one face; 7 × 5 distinct (v, vt, vn) corners.
  REQUIRE(m.triangles.size() == 48);
  CHECK(m.positions.size() == 35);
  CHECK(m.faces.size() == 48);
  for (std::size_t f = 0; f < 48; ++f) CHECK(m.faces[f] == static_cast<int>(f / 2));
  const SurfaceSet s = make_surface_set(obj.spec());
  REQUIRE(s.face_count() == 48);
  CHECK(s.triangular(0));
  CHECK(s.mesh != nullptr);
  for (int f : {0, 17, 47}) {
    const auto& t = m.triangles[static_cast<std::size_t>(f)];
    const Vec3 a = m.positions[static_cast<std::size_t>(t[0])],
               b = m.positions[static_cast<std::size_t>(t[1])],
               c = m.positions[static_cast<std::size_t>(t[2])];
    const SurfaceSample x = s.face(f).eval(0.2, 0.3);
    CHECK(x.p.isApprox(0.5 * a + 0.2 * b + 0.3 * c, 1e-15));
    CHECK(x.p_u == b - a);
    CHECK(x.p_v == c - a);
    CHECK(x.p_uu.norm() + x.p_uv.norm() + x.p_vv.norm() == 0);
    const std::optional<UVSample> st = s.face(f).texture_coordinates(0.2, 0.3);
    REQUIRE(st);
    const Vec2 ta = m.uvs[static_cast<std::size_t>(t[0])],
               tb = m.uvs[static_cast<std::size_t>(t[1])],
               tc = m.uvs[static_cast<std::size_t>(t[2])];
    CHECK(st->st.isApprox(0.5 * ta + 0.2 * tb + 0.3 * tc, 1e-15));
    CHECK(st->st_u == tb - ta);
    CHECK(st->st_v == tc - ta);
  }
}

TEST_CASE("A mesh's shading normal is the interpolated vertex normal with exact derivatives",
          "[mesh][issue17]") {
  const SphereObj obj(8, 5);
  const SurfaceSet s = make_surface_set(obj.spec());
  const TriangleMesh& m = *s.mesh;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(0.05, 0.45);
  double worst = 0;
  for (int f = 0; f < s.face_count(); f += 7) {
    const Surface& face = s.face(f);
    REQUIRE(face.shaded());
    const double u = U(rng), v = U(rng);
    const ShadingSample h = face.shading(u, v);
    const auto& t = m.triangles[static_cast<std::size_t>(f)];
    const Vec3 N = (1 - u - v) * m.normals[static_cast<std::size_t>(t[0])] +
                   u * m.normals[static_cast<std::size_t>(t[1])] +
                   v * m.normals[static_cast<std::size_t>(t[2])];
    CHECK(h.n.isApprox(N.normalized(), 1e-15));
    // n_u, n_v against central differences of n (step 1e-5: truncation ~1e-10).
    const double e = 1e-5;
    const Vec3 fu = (face.shading(u + e, v).n - face.shading(u - e, v).n) / (2 * e);
    const Vec3 fv = (face.shading(u, v + e).n - face.shading(u, v - e).n) / (2 * e);
    worst = std::max({worst, (fu - h.n_u).norm(), (fv - h.n_v).norm()});
    // The frame reports the shading normal, and the second fundamental form it implies.
    const SurfaceFrame fr = face.frame(u, v);
    CHECK(fr.n == h.n);
    CHECK(fr.n_u == h.n_u);
    const SurfaceSample x = face.eval(u, v);
    CHECK(fr.L == Approx(-x.p_u.dot(h.n_u)).margin(1e-15));
    CHECK(fr.N == Approx(-x.p_v.dot(h.n_v)).margin(1e-15));
  }
  INFO("worst derivative error " << worst);
  CHECK(worst < 1e-8);
}

TEST_CASE("The exact normal of a bumped mesh is the normal of p + d n (finite-difference oracle)",
          "[mesh][issue17]") {
  // The bump in texture space by the chain rule (the mesh default): d = h(st(u, v)).
  const SphereObj obj(10, 6);
  const SurfaceSet s = make_surface_set(obj.spec());
  const DisplacementPtr h = make_displacement(R"({"type":"waves","amplitude":0.02,"fu":3,"fv":2})");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.05, 0.45);
  double worst = 0, facet = 0;
  for (int f = 0; f < s.face_count(); f += 5) {
    const DisplacementPtr b = s.bump_for_face(h, f);
    const double u = U(rng), v = U(rng);
    const std::optional<UVSample> st = s.face(f).texture_coordinates(u, v);
    CHECK(b->eval(u, v).d == h->eval(st->st.x(), st->st.y()).d);
    const Vec3 exact = displaced_normal(s.face(f), *b, u, v, NormalMethod::exact);
    const Vec3 oracle = finite_difference_normal(s.face(f), *b, u, v);
    worst = std::max(worst, angle_between(exact, oracle));
    // With no bump the exact normal is the facet's; the shading normal is not.
    const DisplacementPtr flat = make_displacement(R"({"type":"none"})");
    const SurfaceSample x = s.face(f).eval(u, v);
    CHECK(angle_between(displaced_normal(s.face(f), *flat, u, v, NormalMethod::exact),
                        x.p_u.cross(x.p_v)) < 1e-14);
    facet = std::max(facet, angle_between(s.face(f).shading(u, v).n, x.p_u.cross(x.p_v)));
  }
  INFO("worst exact vs oracle " << worst << ", shading vs facet up to " << facet);
  CHECK(worst < 1e-7);
  CHECK(facet > 0.05);  // the shading normal is not the facet normal on a coarse sphere

  // The batch path agrees with the scalar one.
  std::vector<int> faces;
  std::vector<double> u, v;
  for (int f = 0; f < s.face_count(); ++f) faces.push_back(f), u.push_back(0.3), v.push_back(0.2);
  for (const NormalMethod method : {NormalMethod::exact, NormalMethod::first_order,
                                    NormalMethod::surface_gradient, NormalMethod::none}) {
    std::vector<Vec3> p(faces.size()), n(faces.size());
    displace_batch(s, h, faces, u, v, method, p, n);
    for (std::size_t i = 0; i < faces.size(); i += 9) {
      const DisplacementPtr b = s.bump_for_face(h, faces[i]);
      CHECK(angle_between(n[i], displaced_normal(s.face(faces[i]), *b, u[i], v[i], method)) <
            1e-14);
      const Vec3 q = method == NormalMethod::none
                         ? s.face(faces[i]).eval(u[i], v[i]).p
                         : displaced_point(s.face(faces[i]), *b, u[i], v[i]);
      CHECK((p[i] - q).norm() < 1e-14);
    }
  }
}

TEST_CASE("A mesh without normals is flat, and the accuracy study of a shaded one has no bound",
          "[mesh][issue17]") {
  const SphereObj flat(6, 4, false, true);
  const SurfaceSet s = make_surface_set(flat.spec());
  CHECK(!s.face(3).shaded());
  const SurfaceSample x = s.face(3).eval(0.2, 0.2);
  CHECK(s.face(3).frame(0.2, 0.2).n.isApprox(x.p_u.cross(x.p_v).normalized()));
  const DisplacementPtr h = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":2,"fv":2})");
  const AccuracyReport flat_report = accuracy_study(s, h, 4);
  CHECK(flat_report.has_bound);
  CHECK(flat_report.bound_violations == 0);

  const SphereObj smooth(6, 4);
  const AccuracyReport r = accuracy_study(make_surface_set(smooth.spec()), h, 4);
  CHECK(!r.has_bound);
  CHECK(r.points == 48u * 10u);  // 4 × 4 cell centers per face, 10 of them inside u + v ≤ 1
  CHECK(accuracy_report_json(r).find("\"error_bound\": null") != std::string::npos);
}

TEST_CASE("Bad meshes and mesh specs are refused, naming the file and the problem",
          "[mesh][issue17]") {
  CHECK_THROWS_WITH(make_surface_set(R"({"type":"mesh"})"), Catch::Matchers::Contains("path"));
  CHECK_THROWS_WITH(make_surface_set(R"({"type":"mesh","path":"/nonexistent/m.obj"})"),
                    Catch::Matchers::Contains("m.obj"));
  const std::string dir = std::filesystem::temp_directory_path().string();
  const auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = dir + "/wrinkle_bad_" + std::to_string(::getpid()) + name;
    std::ofstream(p) << text;
    return p;
  };
  const std::string mixed =
      write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3\n");
  CHECK_THROWS_WITH(read_triangle_mesh(mixed),
                    Catch::Matchers::Contains("mixed.obj:5") &&
                        Catch::Matchers::Contains("with and without normals"));
  const std::string zero =
      write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n");
  CHECK_THROWS_WITH(read_triangle_mesh(zero), Catch::Matchers::Contains("zero.obj:4"));
  const std::string opposed =
      write("opposed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 -1\nf 1//1 2//2 3//1\n");
  CHECK_THROWS_WITH(make_surface_set(R"({"type":"mesh","path":")" + opposed + "\"}"),
                    Catch::Matchers::Contains("triangle 0") && Catch::Matchers::Contains("90°"));
  const std::string range = write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//2 2//2 3//2\n");
  CHECK_THROWS_WITH(read_triangle_mesh(range), Catch::Matchers::Contains("normal index 2"));
  for (const char* n : {"mixed.obj", "zero.obj", "opposed.obj", "range.obj"})
    std::filesystem::remove(dir + "/wrinkle_bad_" + std::to_string(::getpid()) + n);
}

TEST_CASE(
    "A fine mesh of a sphere renders like the sphere; a coarse one shows its facets only "
    "where the exact normal is asked for",
    "[mesh][render][issue17]") {
  // The sphere tessellated with its exact normals as vertex normals, written as OBJ and
  // rendered as a mesh, against the analytic sphere. First-order shading of a flat bump uses
  // the shading normal: fine meshes match the sphere (mean difference small), and on a coarse
  // mesh the exact normal (the facets') differs from the shading normal much more.
  const auto mesh_of_sphere = [](int resolution) {
    TessellateOptions o;
    o.resolution = resolution;
    const Tessellation t = tessellate(make_surface_set(R"({"type":"sphere","radius":1})"), o);
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("wrinkle_render_sphere_" + std::to_string(::getpid()) + "_" +
                               std::to_string(resolution) + ".obj"))
                                 .string();
    write_triangle_mesh(path, t.mesh);
    return path;
  };
  const auto scene = [](const std::string& surface, const char* bump) {
    return make_scene(std::string(R"({"camera": {"view": [{"translate": [0, 0, -3.4]}], "fovy": 40},
      "lights": [{"position": [3, 4, 3]}],
      "objects": [{"surface": )") +
                      surface +
                      R"(, "bump": {"type": "constant", "value": 0},
        "material": {"albedo": [0.9, 0.5, 0.2], "specular": 0.3, "shininess": 30, "bump": ")" +
                      bump + R"("}}],
      "settings": {"width": 96, "height": 96}})");
  };
  const auto mean_difference = [](const Image& a, const Image& b) {
    double sum = 0;
    for (int y = 0; y < a.height(); ++y)
      for (int x = 0; x < a.width(); ++x)
        for (int c = 0; c < 3; ++c) sum += std::abs(a.at(x, y, c) - b.at(x, y, c));
    return sum / (3.0 * a.width() * a.height());
  };
  const Image sphere = render(scene(R"({"type":"sphere","radius":1})", "first-order"));
  const std::string fine = mesh_of_sphere(96), coarse = mesh_of_sphere(8);
  const auto spec = [](const std::string& p) { return R"({"type":"mesh","path":")" + p + "\"}"; };
  const double fine_diff = mean_difference(render(scene(spec(fine), "first-order")), sphere);
  const double coarse_shading = mean_difference(render(scene(spec(coarse), "first-order")), sphere);
  const double coarse_exact = mean_difference(render(scene(spec(coarse), "exact")), sphere);
  INFO("mean |difference| to the sphere: fine " << fine_diff << ", coarse shading normal "
                                                << coarse_shading << ", coarse exact "
                                                << coarse_exact);
  CHECK(fine_diff < 0.004);
  // Both coarse renders differ from the sphere at the polygonal silhouette (0.019 measured);
  // the facets add as much again where the exact normal is used (0.036): were the exact normal
  // the shading normal, the two would be equal.
  CHECK(coarse_exact > 1.5 * coarse_shading);
  std::filesystem::remove(fine), std::filesystem::remove(coarse);
}

TEST_CASE(
    "A normal map on a mesh decodes in the interpolated MikkTSpace frame (Mikkelsen's "
    "pixel-shader recipe)",
    "[mesh][normal_map][issue17]") {
  // A constant map m = normalize(0.3, −0.2, 1) on the sphere mesh. The mesh carries MikkTSpace
  // corner tangents; at a point inside a triangle the decoded normal must be
  // normalize(m.x T + m.y B + m.z N) with N, T, w interpolated linearly and not renormalized,
  // B = w (N × T), and the first-order normal the renderer lights with must be exactly that.
  const SphereObj obj(12, 6);
  const SurfaceSet s = make_surface_set(obj.spec());
  REQUIRE(s.mesh->corner_tangents.size() == 3 * s.mesh->triangles.size());
  const Vec3 m = Vec3(0.3, -0.2, 1).normalized();
  Image map(4, 4, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) map.at(x, y, c) = static_cast<float>(0.5 * m[c] + 0.5);
  const std::string png = obj.path + ".png";
  write_image(png, map);
  const DisplacementPtr nm = make_displacement(R"({"type":"normal_map","path":")" + png + "\"}");
  const Image back = read_image(png);  // the map as stored (8 bits) and decoded
  const Vec3 md =
      decode_normal(Eigen::Vector4d(back.at(0, 0, 0), back.at(0, 0, 1), back.at(0, 0, 2), 1),
                    NormalMapConvention::opengl);
  double worst = 0, normalized_variant = 0;
  for (int f = 0; f < s.face_count(); f += 11) {
    const DisplacementPtr b = s.bump_for_face(nm, f);
    const double u = 0.3, v = 0.25, a = 1 - u - v;
    const auto& t = s.mesh->triangles[static_cast<std::size_t>(f)];
    const auto& T4 = s.mesh->corner_tangents;
    const std::size_t c = 3 * static_cast<std::size_t>(f);
    const Vec3 N = a * s.mesh->normals[static_cast<std::size_t>(t[0])] +
                   u * s.mesh->normals[static_cast<std::size_t>(t[1])] +
                   v * s.mesh->normals[static_cast<std::size_t>(t[2])];
    const Vec3 T = a * T4[c].head<3>() + u * T4[c + 1].head<3>() + v * T4[c + 2].head<3>();
    const double w = a * T4[c].w() + u * T4[c + 1].w() + v * T4[c + 2].w();
    const Vec3 expected = (md.x() * T + md.y() * w * N.cross(T) + md.z() * N).normalized();
    const Vec3 got = displaced_normal(s.face(f), *b, u, v, NormalMethod::first_order);
    worst = std::max(worst, angle_between(got, expected));
    // The orthonormalized variant (normalized N, T Gram-Schmidt) differs on a curved mesh.
    const Vec3 n1 = N.normalized(), t1 = (T - n1 * n1.dot(T)).normalized();
    const Vec3 variant = (md.x() * t1 + md.y() * w * n1.cross(t1) + md.z() * n1).normalized();
    normalized_variant = std::max(normalized_variant, angle_between(variant, expected));
  }
  INFO("recipe vs ours " << worst << " rad; orthonormalized variant up to " << normalized_variant);
  CHECK(worst < 1e-6);  // float texels: the decoded map normal to ~1e-7
  CHECK(normalized_variant > 1e-4);
  std::filesystem::remove(png);
}

TEST_CASE("A packed mesh evaluates chunks of mixed faces exactly as its faces do",
          "[mesh][issue17]") {
  // The renderer shades a tile's fragments of many small triangles in one call
  // (PackedMesh::eval_chunk): every sample must be the face's own, to the bit.
  const SphereObj obj(12, 6);
  const SurfaceSet s = make_surface_set(obj.spec());
  REQUIRE(s.packed);
  REQUIRE(&s.packed->mesh() == s.mesh.get());
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> pick(0, s.face_count() - 1);
  std::uniform_real_distribution<double> w(0, 1);
  int face[kChunk];
  double u[kChunk], v[kChunk];
  for (int i = 0; i < kChunk; ++i) {
    face[i] = i % 5 == 4 ? face[i - 1] : pick(rng);  // runs of one face, as in a row of pixels
    u[i] = w(rng), v[i] = w(rng) * (1 - u[i]);
  }
  SampleChunk S;
  ShadingChunk H;
  TextureChunk T;
  s.packed->eval_chunk(face, u, v, kChunk, S, &H, &T);
  int differing = 0;
  for (int i = 0; i < kChunk; ++i) {
    const Surface& f = s.face(face[i]);
    const SurfaceSample e = f.eval(u[i], v[i]);
    const ShadingSample h = f.shading(u[i], v[i]);
    const UVSample t = *f.texture_coordinates(u[i], v[i]);
    const TangentSpace ts = *f.tangent_space(u[i], v[i]),
                       tp = *s.packed->tangent_space(face[i], u[i], v[i]);
    const SurfaceSample g = S.get(i);
    for (int k = 0; k < 3; ++k) {
      differing += g.p[k] != e.p[k] || g.p_u[k] != e.p_u[k] || g.p_v[k] != e.p_v[k];
      differing += g.p_uu[k] != 0 || g.p_uv[k] != 0 || g.p_vv[k] != 0;
      differing += H.n[k][i] != h.n[k] || H.n_u[k][i] != h.n_u[k] || H.n_v[k][i] != h.n_v[k];
      differing += ts.N[k] != tp.N[k] || ts.T[k] != tp.T[k];
    }
    for (int k = 0; k < 2; ++k)
      differing += T.st[k][i] != t.st[k] || T.st_u[k][i] != t.st_u[k] || T.st_v[k][i] != t.st_v[k];
    differing += ts.w != tp.w;
  }
  CHECK(differing == 0);
}

TEST_CASE("Batches on a mesh take any faces per chunk and agree with face-by-face evaluation",
          "[mesh][issue17]") {
  // The same points through the packed path and through the per-face path (the set without
  // its packed mesh): a bump in UV space (the waves' SIMD and scalar sines may differ in the
  // last bits: 1e-13 rad), a normal map (the same arithmetic: equal to the bit), and a solid
  // texture, which binds per face and takes the per-face path in both.
  const SphereObj obj(16, 8);
  SurfaceSet fast = make_surface_set(obj.spec());
  REQUIRE(fast.packed);
  SurfaceSet slow = fast;
  slow.packed.reset();
  Image map(8, 8, 3);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const Vec3 m = Vec3(0.4 * std::sin(x), 0.3 * std::cos(y), 1).normalized();
      for (int c = 0; c < 3; ++c) map.at(x, y, c) = static_cast<float>(0.5 * m[c] + 0.5);
    }
  const DisplacementPtr normal_map = std::make_shared<NormalMapDisplacement>(
      std::make_shared<const Texture>(map), NormalMapConvention::opengl, NormalMapLookup{},
      nullptr);
  REQUIRE(normal_map->evaluates_on(*fast.packed));
  const DisplacementPtr waves =
      make_displacement(R"({"type":"waves","amplitude":0.02,"fu":3,"fv":2})");
  const DisplacementPtr solid = make_displacement(
      R"({"type":"solid","amplitude":0.05,"field":{"type":"fbm","frequency":2}})");
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, fast.face_count() - 1);
  std::uniform_real_distribution<double> w(0, 1);
  const std::size_t n = 1000;
  std::vector<int> faces(n);
  std::vector<double> u(n), v(n);
  for (std::size_t i = 0; i < n; ++i) {
    faces[i] = i % 3 ? faces[i - 1] : pick(rng);
    u[i] = w(rng), v[i] = w(rng) * (1 - u[i]);
  }
  for (const auto& [name, bump, tolerance] :
       {std::tuple{"waves", waves, 1e-13}, std::tuple{"normal map", normal_map, 0.0},
        std::tuple{"solid", solid, 0.0}})
    for (const NormalMethod m : {NormalMethod::exact, NormalMethod::first_order}) {
      std::vector<Vec3> pf(n), nf(n), ps(n), ns(n);
      displace_batch(fast, bump, faces, u, v, m, pf, nf);
      displace_batch(slow, bump, faces, u, v, m, ps, ns);
      double worst = 0, worst_p = 0;
      for (std::size_t i = 0; i < n; ++i) {
        worst = std::max(worst, std::atan2(nf[i].cross(ns[i]).norm(), nf[i].dot(ns[i])));
        worst_p = std::max(worst_p, (pf[i] - ps[i]).norm());
      }
      INFO(name << ", " << kNormalMethodNames.name(m) << ": " << worst << " rad, " << worst_p);
      CHECK(worst <= tolerance);
      CHECK(worst_p <= tolerance);
    }
  // Bad points are refused on the packed path as on the other, naming the problem.
  faces[7] = fast.face_count();
  std::vector<Vec3> out(n);
  CHECK_THROWS_AS(displace_batch(fast, waves, faces, u, v, NormalMethod::exact, {}, out),
                  IndexError);
  faces[7] = 0, u[9] = std::nan("");
  CHECK_THROWS_WITH(
      displace_batch(fast, waves, faces, u, v, NormalMethod::exact, {}, out),
      Catch::Matchers::Contains("(u, v)[9]") && Catch::Matchers::Contains("not finite"));
}
