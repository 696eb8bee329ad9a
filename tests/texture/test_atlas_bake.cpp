// Maps baked into a mesh's atlas against its own frame (issue 18.2): an engine that decodes
// them gets the exact normal back up to quantization, on meshes of any resolution.
#include <catch2/catch.hpp>

#include "test_common.hpp"

using namespace wrinkle;

namespace {
std::string data(const std::string& f) { return std::string(WRINKLE_TEST_DATA) + "/" + f; }
}  // namespace

TEST_CASE("An engine decodes an atlas bake to the exact normal within the quantization bound",
          "[bake][atlas][issue18]") {
  // At every covered texel center: the angle between the exact normal and the normal a glTF
  // renderer forms from the stored texel in the mesh's interpolated frame, at 8 and 16 bits,
  // is within the quantization bound + 0.05° (the goal), for coarse and fine meshes, a
  // one-face torus, a subdivision surface with its own UVs and one with a generated atlas.
  struct Case {
    std::string surface, bump;
    int resolution;
  };
  const std::string torus = R"({"type":"torus","major_radius":1,"minor_radius":0.4})";
  const std::string waves = R"({"type":"waves","amplitude":0.01,"fu":12,"fv":6})";
  const std::vector<Case> cases = {
      {torus, waves, 3},
      {torus, waves, 48},
      {R"({"type":"subdivision","mesh":")" + data("grid.obj") + "\"}", waves, 2},
      {R"({"type":"subdivision","mesh":")" + data("cube.obj") + "\"}",
       R"({"type":"waves","amplitude":0.02,"fu":2,"fv":3})", 5},
  };
  for (const Case& c : cases) {
    const SurfaceSet s = make_surface_set(c.surface);
    TessellateOptions o;
    o.resolution = c.resolution;
    o.atlas.size = 128;
    Tessellation t = tessellate(s, o);
    t.mesh.corner_tangents = mikktspace_tangents(t.mesh);
    AtlasBakeOptions b;
    b.size = 128;
    b.keep_samples = true;
    const AtlasBake bake = bake_atlas(s, make_displacement(c.bump), t, b);
    REQUIRE(bake.texel.size() > 128u * 128u / 3);
    for (const int bits : {8, 16}) {
      const EngineLoss l = engine_loss(bake, bits);
      INFO(c.surface << " at resolution " << c.resolution << ", " << bits << " bits: max "
                     << l.angle.max << "°, bound " << l.bound << "°");
      CHECK(l.angle.max <= l.bound + 0.05);
    }
    // Not a frame-blind bake: decoded in a frame renormalized and orthogonalized (what the
    // variants engines must not use do), the coarse torus is off by far more.
    if (c.resolution == 3) {
      double worst = 0;
      for (std::size_t k = 0; k < bake.texel.size(); ++k) {
        const Vec3 N = bake.N[k].normalized();
        const Vec3 T = (bake.T[k] - N * N.dot(bake.T[k])).normalized();
        const int i = static_cast<int>(bake.texel[k] % 128),
                  j = static_cast<int>(bake.texel[k] / 128);
        const Vec3 rgb(bake.map.at(i, j, 0), bake.map.at(i, j, 1), bake.map.at(i, j, 2));
        worst = std::max(worst, angle_between(engine_normal(rgb, N, T, bake.w[k] < 0 ? -1 : 1,
                                                            NormalMapConvention::opengl),
                                              bake.normal[k]) *
                                    180 / kPi);
      }
      INFO("orthonormalized frame: " << worst << "°");
      CHECK(worst > 1.0);
    }
  }
  // Gutters: every texel of the 8 rings around the charts is filled, the rest stays flat.
  const SurfaceSet cube =
      make_surface_set(R"({"type":"subdivision","mesh":")" + data("cube.obj") + "\"}");
  TessellateOptions o;
  o.resolution = 2;
  o.atlas.size = 64;
  Tessellation t = tessellate(cube, o);
  t.mesh.corner_tangents = mikktspace_tangents(t.mesh);
  AtlasBakeOptions b;
  b.size = 64;
  const AtlasBake bake = bake_atlas(cube, make_displacement(R"({"type":"none"})"), t, b);
  // 6 charts of 13² texels in cells of 21²: 3 × 2 cells are 63 × 42 texels, all filled.
  CHECK(bake.covered == 6u * 13u * 13u);
  CHECK(bake.texel.empty());  // samples kept only when asked
  CHECK(bake.covered + bake.dilated >= 63u * 42u);
  CHECK_THROWS_WITH(bake_atlas(cube, make_displacement(R"({"type":"none"})"), Tessellation{}, b),
                    Catch::Contains("no triangles"));
  Tessellation untangled = t;
  untangled.mesh.corner_tangents.clear();
  CHECK_THROWS_WITH(bake_atlas(cube, make_displacement(R"({"type":"none"})"), untangled, b),
                    Catch::Contains("corner tangents"));
}

TEST_CASE("A bake counts the texels whose frame is nearly singular", "[bake][atlas][issue18]") {
  // A torus of 2 cells a side is flat: its opposite normals cancel in the interpolated frame,
  // and a tangent-space map cannot be decoded there (8-bit error up to 173°). At 3 cells the
  // frame is far from orthonormal but sound (error within the 1.34° bound).
  const SurfaceSet s = make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})");
  const DisplacementPtr waves =
      make_displacement(R"({"type":"waves","amplitude":0.01,"fu":12,"fv":6})");
  const auto singular = [&](int resolution) {
    EngineAssetOptions o;
    o.resolution = resolution;
    o.map.size = 64;
    return make_engine_asset(s, waves, o).bake.singular;
  };
  CHECK(singular(2) > 100);
  CHECK(singular(3) == 0);
  CHECK(singular(48) == 0);
}
