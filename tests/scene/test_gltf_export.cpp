// glTF export (issue 18): files that read back as written, and a round trip through an
// engine's decode that keeps wrinkle's exact normals.
#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>

#include "gltf_builder.hpp"
#include "test_common.hpp"

using namespace wrinkle;

namespace {

const char* kTorus = R"({"type":"torus","major_radius":1,"minor_radius":0.4})";
const char* kWaves = R"({"type":"waves","amplitude":0.01,"fu":20,"fv":20})";

// The PSNR of two renders over their RGB, in dB (8-bit quantized as a framebuffer stores them).
double psnr(const Image& a, const Image& b) {
  double se = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = std::round(255 * a.at(x, y, c)) - std::round(255 * b.at(x, y, c));
        se += d * d;
      }
  const double mse = se / (3.0 * a.width() * a.height());
  return mse == 0 ? 1e9 : 10 * std::log10(255.0 * 255.0 / mse);
}

// What `wrinkle export` makes of the torus bumped by the waves: the welded mesh at `resolution`
// with MikkTSpace tangents, and the bake of a `size`² map against it.
struct Exported {
  Tessellation t;
  AtlasBake bake;
  GltfExport file;
};
Exported export_torus(int resolution, int size) {
  const SurfaceSet torus = make_surface_set(kTorus);
  TessellateOptions o;
  o.resolution = resolution;
  Exported x;
  x.t = tessellate(torus, o);
  x.t.mesh.corner_tangents = mikktspace_tangents(x.t.mesh);
  AtlasBakeOptions b;
  b.size = size;
  b.keep_samples = size <= 256;
  x.bake = bake_atlas(torus, make_displacement(kWaves), x.t, b);
  x.file.mesh = x.t.mesh;
  x.file.normal_map = x.bake.map;
  return x;
}

}  // namespace

TEST_CASE("An exported glTF reads back as written: welded mesh, atlas, tangents, normal map",
          "[gltf][export][issue18]") {
  const Exported ex = export_torus(12, 64);
  const Tessellation& t = ex.t;
  const AtlasBake& bake = ex.bake;
  const GltfExport& e = ex.file;
  for (const char* ext : {"glb", "gltf"}) {
    const std::string path = test::temp_path(std::string("export.") + ext);
    write_gltf(path, e);
    GltfAsset a = read_gltf(path, {.images = true});
    INFO(ext);
    REQUIRE(a.primitives.size() == 1);
    const TriangleMesh& m = a.primitives[0].mesh;
    // The torus's seams keep two vertices of one position (their UVs differ): no split by
    // tangents is needed on a torus, so the vertex count is the welded mesh's.
    CHECK(m.positions.size() == t.mesh.positions.size());
    REQUIRE(m.triangles == t.mesh.triangles);
    double dp = 0, dn = 0, dt = 0, duv = 0;
    for (std::size_t k = 0; k < m.positions.size(); ++k) {
      dp = std::max(dp, (m.positions[k] - t.mesh.positions[k]).norm());
      dn = std::max(dn, (m.normals[k] - t.mesh.normals[k]).norm());
      duv = std::max(duv, (m.uvs[k] - t.mesh.uvs[k]).norm());
    }
    REQUIRE(a.primitives[0].tangents.size() == m.positions.size());
    for (std::size_t f = 0; f < m.triangles.size(); ++f)
      for (std::size_t c = 0; c < 3; ++c) {
        const Eigen::Vector4d& x =
            a.primitives[0].tangents[static_cast<std::size_t>(m.triangles[f][c])];
        const Eigen::Vector4d& y = t.mesh.corner_tangents[3 * f + c];
        dt = std::max(dt, (x.head<3>() - y.head<3>()).norm());
        CHECK(x.w() == y.w());  // the bitangent sign as written, never flipped
      }
    CHECK(dp < 2e-7);  // floats: about 2⁻²⁴ of the torus's size
    CHECK(dn < 2e-7);
    CHECK(dt < 2e-7);
    CHECK(duv < 2e-7);
    REQUIRE(a.materials.size() == 1);
    REQUIRE(a.materials[0].normal_texture);
    const Image& map = a.images[static_cast<std::size_t>(a.materials[0].normal_texture->image)];
    REQUIRE(map.width() == 64);
    double dmap = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        for (int c = 0; c < 3; ++c)
          dmap =
              std::max(dmap, std::abs(static_cast<double>(map.at(x, y, c)) - bake.map.at(x, y, c)));
    CHECK(dmap <= 0.5 / 255 + 1e-7);  // the map, quantized to 8 bits and nothing else
    CHECK(a.materials[0].metallic == 0);
    std::filesystem::remove(path);
  }
  // Refused, naming the file; no file is left.
  const std::string bad = test::temp_path("bad.glb");
  GltfExport empty;
  CHECK_THROWS_WITH(write_gltf(bad, empty),
                    Catch::Contains(bad) && Catch::Contains("no triangles"));
  GltfExport nan = e;
  nan.mesh.positions[3].x() = std::nan("");
  CHECK_THROWS_WITH(write_gltf(bad, nan),
                    Catch::Contains("vertex 3") && Catch::Contains("not finite"));
  CHECK_FALSE(std::filesystem::exists(bad));
  CHECK_THROWS_WITH(write_gltf(test::temp_path("x.obj"), e), Catch::Contains(".gltf or .glb"));
}

TEST_CASE("Export, import, render: what an engine draws is wrinkle's exact normal (≥ 40 dB)",
          "[gltf][export][render][issue18][slow]") {
  // Issue 18.6: a bumped torus exported with a 2048² 8-bit map, read back as an asset and drawn
  // with the map decoded in the file's frame (first-order, Mikkelsen's recipe), against the
  // analytic torus drawn with its exact normal, same camera, light and material.
  const SurfaceSet torus = make_surface_set(kTorus);
  const DisplacementPtr waves = make_displacement(kWaves);
  const std::string path = test::temp_path("roundtrip.glb");
  write_gltf(path, export_torus(256, 2048).file);
  const Scene imported = make_gltf_scene(path);
  std::filesystem::remove(path);
  REQUIRE(imported.world.objects.size() == 1);
  RenderObject asset = imported.world.objects[0];
  RenderObject exact;
  exact.surface = torus;
  exact.bump = waves;
  exact.resolution = 256;
  Material m;
  m.albedo = Vec3(0.8, 0.45, 0.25);
  m.specular = 0.5, m.shininess = 40;
  m.bump_method = NormalMethod::exact;
  exact.material = m;
  m.bump_method = asset.material.bump_method;  // the asset's (first-order: the map's normal)
  asset.material = m;
  RenderSettings s;
  s.width = s.height = 400;
  const Mat4 view = look_at(Vec3(0, -2.2, 2.2), Vec3::Zero(), Vec3(0, 0, 1));
  const Mat4 proj = perspective(40, 1, 0.5, 20);
  const std::vector<Light> lights{{Vec3(2, 3, 4), Vec3(1, 1, 1)}};
  const Image a = render({asset}, view, proj, lights, s);
  const Image x = render({exact}, view, proj, lights, s);
  // Without the map the same mesh is far off: the comparison sees the bump.
  RenderObject bare = asset;
  bare.bump = nullptr;
  const Image n = render({bare}, view, proj, lights, s);
  const double with_map = psnr(a, x), without = psnr(n, x);
  INFO("PSNR with the map " << with_map << " dB, without " << without << " dB");
  CHECK(with_map >= 40);
  CHECK(without < 35);
}
