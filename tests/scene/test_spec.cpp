#include <cstdint>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>
#include <unistd.h>

#include "test_common.hpp"

using namespace wrinkle;

namespace {
// The error's field() must name the path, and its message must contain `what`.
void expect_spec_error(const std::string& json, bool surface, const std::string& field,
                       const std::string& what) {
  INFO(json);
  try {
    if (surface)
      make_surface(json);
    else
      make_displacement(json);
    FAIL("no exception for " << json);
  } catch (const SpecError& e) {
    CHECK(e.field() == field);
    CHECK_THAT(e.what(), Catch::Contains(what) && Catch::Contains(field));
  }
}
}  // namespace

TEST_CASE("Every built-in spec builds", "[spec]") {
  for (const auto& s : test::surface_specs()) CHECK(make_surface(s.json)->type() == s.name);
  for (const auto& b : test::bump_specs()) CHECK(make_displacement(b.json)->type() == b.name);
}

TEST_CASE("Bad surface specs name the field and the value", "[spec]") {
  expect_spec_error(R"({"type":"spheer","radius":1})", true, "surface.type",
                    "unknown type 'spheer'");
  expect_spec_error(R"({"radius":1})", true, "surface.type", "missing");
  expect_spec_error(R"({"type":3})", true, "surface.type", "expected a string");
  expect_spec_error(R"({"type":"sphere"})", true, "surface.radius", "missing");
  expect_spec_error(R"({"type":"sphere","radius":-2})", true, "surface.radius", "positive, got -2");
  expect_spec_error(R"({"type":"sphere","radius":"1"})", true, "surface.radius",
                    "expected a number, got string");
  expect_spec_error(R"({"type":"sphere","radius":1e999})", true, "surface", "number overflow");
  expect_spec_error(R"({"type":"sphere","radius":1,"radious":2})", true, "surface.radious",
                    "unknown field");
  expect_spec_error(R"({"type":"torus","major_radius":1,"minor_radius":1.5})", true,
                    "surface.minor_radius", "less than major_radius");
  expect_spec_error(R"({"type":"torus","major_radius":1,"minor_radius":1})", true,
                    "surface.minor_radius", "less than major_radius");
  expect_spec_error(R"({"type":"cone","radius":1,"height":0})", true, "surface.height",
                    "positive, got 0");
  expect_spec_error(R"({"type":"bezier","control_points":[[0,0,0]]})", true,
                    "surface.control_points", "array of 16 points");
  expect_spec_error(R"({"type":"revolution","profile":[[1,0],[1,1],[-1,2],[1,3]]})", true,
                    "surface.profile[2]", "non-negative");
  expect_spec_error(R"({"type":"revolution","profile":[[1,0],[1,1],[1,"x"],[1,3]]})", true,
                    "surface.profile[2][1]", "expected a number");
  expect_spec_error(R"([1,2])", true, "surface", "expected a JSON object");
  expect_spec_error(R"({"type":"sphere",)", true, "surface", "invalid JSON");
}

TEST_CASE("Bad bump specs name the field and the value", "[spec]") {
  expect_spec_error(R"({"type":"waves","amplitude":0.1,"fu":1})", false, "bump.fv", "missing");
  expect_spec_error(R"({"type":"gaussian","amplitude":0.1,"u0":0,"v0":0,"sigma":-1})", false,
                    "bump.sigma", "positive, got -1");
  expect_spec_error(R"({"type":"noise","amplitude":1,"frequency":2,"octaves":40})", false,
                    "bump.octaves", "from 1 to 16, got 40");
  expect_spec_error(R"({"type":"noise","amplitude":1,"frequency":2,"octaves":2.5})", false,
                    "bump.octaves", "whole number");
  expect_spec_error(
      R"({"type":"sum","terms":[{"type":"waves","amplitude":1,"fu":1,"fv":1},{"type":"waves"}]})",
      false, "bump.terms[1].amplitude", "missing");
  expect_spec_error(R"({"type":"scale","factor":2,"bump":{"type":"gaussian","amplitude":true}})",
                    false, "bump.bump.amplitude", "expected a number, got boolean");
  expect_spec_error(R"({"type":"sum","terms":[]})", false, "bump.terms", "non-empty");
}

TEST_CASE("Spec arguments: @file reads a file, a missing file is an error", "[spec]") {
  CHECK(read_spec_argument(R"({"type":"plane"})").json == R"({"type":"plane"})");
  CHECK(read_spec_argument(R"({"type":"plane"})").folder.empty());
  CHECK_THROWS_WITH(read_spec_argument("@/nonexistent/spec.json"),
                    Catch::Contains("/nonexistent/spec.json"));
}

TEST_CASE("Subdivision specs build surface sets, their errors name the field or file",
          "[spec][subdivision]") {
  const std::string mesh = std::string(WRINKLE_TEST_DATA) + "/grid.obj";
  const SurfaceSet set =
      make_surface_set(R"({"type":"subdivision","mesh":")" + mesh + R"(","level":4})");
  CHECK(set.face_count() == 25);
  REQUIRE(set.subdivision);
  CHECK(set.subdivision->options().level == 4);
  CHECK(make_surface_set(R"({"type":"torus","major_radius":1,"minor_radius":0.4})").face_count() ==
        1);
  expect_spec_error(R"({"type":"subdivision","mesh":")" + mesh + R"("})", true, "surface.type",
                    "make_surface_set");
  const auto set_error = [&](const std::string& json, const std::string& field,
                             const std::string& what) {
    INFO(json);
    try {
      make_surface_set(json);
      FAIL("no exception");
    } catch (const SpecError& e) {
      CHECK(e.field() == field);
      CHECK_THAT(e.what(), Catch::Contains(what));
    }
  };
  set_error(R"({"type":"subdivision"})", "surface.mesh", "missing");
  set_error(R"({"type":"subdivision","mesh":")" + mesh + R"(","scheme":"doo-sabin"})",
            "surface.scheme", "unknown value 'doo-sabin'");
  set_error(R"({"type":"subdivision","mesh":")" + mesh + R"(","level":0})", "surface.level",
            "from 1 to 10");
  set_error(R"({"type":"subdivision","mesh":")" + std::string(WRINKLE_TEST_DATA) +
                R"(/cube.obj","bump_coordinates":"uv"})",
            "surface.bump_coordinates", "has none");
  CHECK_THROWS_AS(make_surface_set(R"({"type":"subdivision","mesh":"/nonexistent.obj"})"),
                  MeshError);
}

TEST_CASE("Texture-space bumps on subdivision faces follow the chain rule", "[spec][subdivision]") {
  const std::string mesh = std::string(WRINKLE_TEST_DATA) + "/grid.obj";
  const SurfaceSet set = make_surface_set(R"({"type":"subdivision","mesh":")" + mesh +
                                          R"(","bump_coordinates":"uv"})");
  const auto bump = make_displacement(R"({"type":"waves","amplitude":0.01,"fu":3,"fv":2})");
  const DisplacementPtr d = set.bump_for_face(bump, 12);
  const double h = 1e-6;
  for (const Vec2& q : test::random_points(30, 47, 0.05, 0.95)) {
    const BumpSample b = d->eval(q.x(), q.y());
    CHECK(
        b.d_u ==
        Approx((d->eval(q.x() + h, q.y()).d - d->eval(q.x() - h, q.y()).d) / (2 * h)).margin(1e-9));
    CHECK(
        b.d_v ==
        Approx((d->eval(q.x(), q.y() + h).d - d->eval(q.x(), q.y() - h).d) / (2 * h)).margin(1e-9));
    // On the grid's center face (s, t) = ((2 + u) / 5, (2 + v) / 5): d is the bump at (s, t).
    CHECK(b.d == Approx(bump->eval((2 + q.x()) / 5, (2 + q.y()) / 5).d).margin(1e-14));
  }
}

TEST_CASE("Scenes parse, render, and name the path of a bad field", "[spec][scene]") {
  const std::string good =
      R"({"camera":{"view":[{"translate":[0,0,-3]}],"fovy":40,"near":0.5,"far":10},
    "lights":[{"position":[3,4,2]}],
    "objects":[{"surface":{"type":"sphere","radius":1},"bump":{"type":"waves","amplitude":0.01,"fu":4,"fv":4},
                "material":{"albedo":[0.2,0.6,0.3],"bump":"exact"},"model":[{"rotate_x":-90},{"scale":1.0}]}],
    "settings":{"width":32,"height":24,"clear":[0,0,0,1]}})";
  const Scene s = make_scene(good);
  CHECK(s.world.objects.size() == 1);
  CHECK(s.settings.width == 32);
  const Image img = render(s);
  CHECK(img.width() == 32);
  CHECK(img.height() == 24);
  CHECK(img.at(16, 12, 1) > img.at(16, 12, 0));  // the green sphere fills the center
  CHECK(img.at(0, 0, 0) == 0.0f);                // clear color in the corner
  const auto error = [](const std::string& json, const std::string& field) {
    INFO(json);
    try {
      make_scene(json);
      FAIL("no exception");
    } catch (const SpecError& e) {
      CHECK(e.field() == field);
    }
  };
  error(R"({"objects":[]})", "scene.camera");
  error(R"({"camera":{"view":[]},"objects":[{"surface":{"type":"sphere","radius":-1}}]})",
        "scene.objects[0].surface.radius");
  error(
      R"({"camera":{"view":[]},"objects":[{"surface":{"type":"plane"},"material":{"albedo":[1,"x",0]}}]})",
      "scene.objects[0].material.albedo[1]");
  error(R"({"camera":{"view":[{"spin":3}]},"objects":[]})", "scene.camera.view[0].spin");
  error(R"({"camera":{"view":[],"fovy":200},"objects":[]})", "scene.camera.fovy");
  error(R"({"camera":{"view":[]},"objects":[],"settings":{"width":0}})", "scene.settings.width");
  error(R"({"camera":{"view":[]},"objects":[],"extra":1})", "scene.extra");
  // Materials, environments, blending and settings of the full renderer.
  const std::string P = R"({"camera":{"view":[]},"objects":[{"surface":{"type":"plane"},)";
  error(P + R"("material":{"shading":"toon"}}]})", "scene.objects[0].material.shading");
  error(P + R"("material":{"opacity":1.5}}]})", "scene.objects[0].material.opacity");
  error(P + R"("material":{"blend":{"func":"SRC_ALPHA,HALF"}}}]})",
        "scene.objects[0].material.blend.func");
  error(P + R"("material":{"blend":{"equation":"ADD,MAX,MIN"}}}]})",
        "scene.objects[0].material.blend.equation");
  error(P + R"("material":{"reflection":{"type":"mirror"}}}]})",
        "scene.objects[0].material.reflection.type");
  error(P + R"("material":{"reflection":{"type":"capture","size":0}}}]})",
        "scene.objects[0].material.reflection.size");
  error(
      P + R"("material":{"reflection":{"type":"capture","box":{"min":[0,0,0],"max":[1,-1,1]}}}}]})",
      "scene.objects[0].material.reflection.box");
  error(P + R"("material":{"texture":{"path":"a.png","filter":"cubic"}}}]})",
        "scene.objects[0].material.texture.filter");
  error(P + R"("material":{"solid":{"field":{"type":"marble"},"colors":[[1,0,0]]}}}]})",
        "scene.objects[0].material.solid.colors");
  error(P + R"("displace":true}]})", "scene.objects[0].displace");
  error(
      R"({"camera":{"view":[]},"objects":[],"environment":{"type":"cube-map","faces":["a.png"]}})",
      "scene.environment.faces");
  error(R"({"camera":{"view":[]},"objects":[],"environment":{"type":"dome","path":"a.png"}})",
        "scene.environment.type");
  error(R"({"camera":{"view":[]},"objects":[],"settings":{"background":"sky"}})",
        "scene.settings.background");
  error(R"({"camera":{"view":[]},"objects":[],"settings":{"target":"rgb565"}})",
        "scene.settings.target");
  error(R"({"camera":{"view":[]},"objects":[],"settings":{"threads":-1}})",
        "scene.settings.threads");
  // A missing image names the file.
  CHECK_THROWS_WITH(
      make_scene(
          R"({"camera":{"view":[]},"objects":[],"environment":{"type":"lat-long","path":"/nonexistent/env.exr"}})"),
      Catch::Contains("/nonexistent/env.exr"));
  // Everything together parses to what it says.
  const Scene full = make_scene(
      std::string(
          R"({"camera":{"view":[]},"objects":[{"surface":{"type":"plane"},"bump":{"type":"none"},
    "displace":true,"material":{"shading":"phong","opacity":0.5,"blend":{"func":"ONE,ONE","equation":"MAX"},
    "depth_write":true,"reflection":{"type":"capture","size":16,"gloss":8,"reflectivity":0.3,
    "box":{"min":[-1,-1,-1],"max":[1,1,1]}},"solid":{"field":{"type":"checker"}}}}],
    "environment":{"type":"lat-long","path":")") +
      WRINKLE_TEST_DATA + R"(/top_left_white.png"},
    "settings":{"background":"environment","target":"float","threads":3,"sort_translucent":false}})");
  const Material& m = full.world.objects[0].material;
  CHECK(full.world.objects[0].displace);
  CHECK(m.shading == ShadingModel::phong);
  CHECK(m.translucent());
  CHECK(m.blend->src_rgb == BlendFactor::one);
  CHECK(m.blend->equation_alpha == BlendEquation::max);
  CHECK(m.depth_write);
  CHECK(m.reflection == Reflection::capture);
  CHECK(m.capture_size == 16);
  CHECK(m.gloss == 8);
  CHECK(m.reflectivity == 0.3);
  CHECK(m.capture_box.has_value());
  CHECK(m.solid != nullptr);
  CHECK(full.world.environment != nullptr);
  CHECK(full.settings.background_environment);
  CHECK(full.settings.target == RenderTarget::float32);
  CHECK(full.settings.threads == 3);
  CHECK(!full.settings.sort_translucent);
}

TEST_CASE("Oversized and deeply nested JSON is refused", "[spec][limits]") {
  std::string deep = R"({"type":"sum","terms":[)";
  for (int k = 0; k < 40; ++k) deep += R"({"type":"sum","terms":[)";
  deep += R"({"type":"none"})";
  for (int k = 0; k < 41; ++k) deep += "]}";
  CHECK_THROWS_WITH(make_displacement(deep), Catch::Contains("nested deeper than 64 levels"));
  std::string nested(100000, '[');  // would recurse 10⁵ levels deep in a naive reader
  CHECK_THROWS_WITH(make_surface(nested), Catch::Contains("nested deeper than 64"));
  std::string shallow = R"({"type":"sum","terms":[{"type":"sum","terms":[{"type":"none"}]}]})";
  CHECK_NOTHROW(make_displacement(shallow));
}

TEST_CASE("Inputs over the memory budget are refused before allocating", "[limits]") {
  struct Restore {
    ~Restore() { set_memory_budget(0); }
  } restore;
  set_memory_budget(16);  // bytes: less than even the 2 × 2 test image decodes to (32)
  CHECK_THROWS_WITH(read_image(std::string(WRINKLE_TEST_DATA) + "/top_left_white.png"),
                    Catch::Contains("over the memory budget"));
  CHECK_THROWS_WITH(read_control_mesh(std::string(WRINKLE_TEST_DATA) + "/cube.obj"),
                    Catch::Contains("over the memory budget"));
  const Scene s = make_scene(
      R"({"camera":{"view":[]},"objects":[{"surface":{"type":"plane"}}],"settings":{"width":64,"height":64}})");
  CHECK_THROWS_WITH(
      render(s), Catch::Contains("render: the scene") && Catch::Contains("over the memory budget"));
  set_memory_budget(0);
  CHECK(memory_budget() >= (std::size_t{1} << 20));
  CHECK_NOTHROW(render(s));
}

namespace {
// A temporary folder removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("wrinkle_spec_" + std::to_string(::getpid()) + "_" +
            std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string scene_error(const std::string& json) {
  try {
    make_scene(json);
  } catch (const SpecError& e) {
    return e.field() + " | " + e.detail();
  }
  return "no error";
}
}  // namespace

TEST_CASE("A degenerate camera is refused, naming its field", "[spec][issue15]") {
  // Issue 15.3: eye = center or up ∥ view direction rendered a black image and exited 0.
  CHECK_THROWS_AS(look_at(Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(0, 0, 1)), SpecError);
  CHECK_THROWS_WITH(look_at(Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3(0, 0, 1)),
                    Catch::Contains("up: is parallel"));
  CHECK_THROWS_WITH(look_at(Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3(0, 0, -3)),
                    Catch::Contains("up: is parallel"));
  CHECK_THROWS_WITH(look_at(Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3::Zero()),
                    Catch::Contains("up: must not be the zero"));
  CHECK_THROWS_WITH(look_at(Vec3(0, 0, NAN), Vec3(0, 0, 0), Vec3(0, 1, 0)),
                    Catch::Contains("eye: must be finite"));
  // Nearly parallel but still a camera: accepted, and orthonormal.
  const Mat4 v = look_at(Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3(1e-6, 0, 1));
  CHECK(
      (v.block<3, 3>(0, 0) * v.block<3, 3>(0, 0).transpose() - Eigen::Matrix3d::Identity()).norm() <
      1e-12);
  const std::string pre = R"({"objects":[],"camera":{"look_at":)";
  CHECK(scene_error(pre + R"({"eye":[1,1,1],"center":[1,1,1]}}})")
            .rfind("scene.camera.look_at.center | must differ from eye", 0) == 0);
  CHECK(scene_error(pre + R"({"eye":[0,0,4],"center":[0,0,0]}}})")
            .rfind("scene.camera.look_at.up | is parallel", 0) == 0);
  CHECK(scene_error(pre + R"({"eye":[0,0,4],"center":[0,0,0],"up":[0,1,0]}}})") == "no error");
}

TEST_CASE("Camera range errors name the field that is wrong", "[spec][issue15]") {
  // Issue 15.5: near = -1 was reported as "far".
  const std::string pre = R"({"objects":[],"camera":{"view":[],)";
  CHECK(scene_error(pre + R"("near":-1}})") == "scene.camera.near | must be positive, got -1");
  CHECK(scene_error(pre + R"("near":0.05,"far":0.01}})") ==
        "scene.camera.far | must be greater than near (0.05), got 0.01");
  CHECK(scene_error(pre + R"("near":2,"far":1}})")
            .rfind("scene.camera.far | must be greater than near (2", 0) == 0);
  CHECK(scene_error(pre + R"("fovy":180}})").rfind("scene.camera.fovy", 0) == 0);
}

TEST_CASE("A misspelt field is named, with the nearest accepted one", "[spec][issue15]") {
  // Issue 15.5: "minor_raduis" reported only "minor_radius: missing".
  expect_spec_error(R"({"type":"torus","major_radius":1,"minor_raduis":0.4})", true,
                    "surface.minor_radius",
                    "unknown field 'minor_raduis': did you mean 'minor_radius'?");
  expect_spec_error(R"({"type":"torus","major_raduis":1,"minor_radius":0.4})", true,
                    "surface.major_radius",
                    "unknown field 'major_raduis': did you mean 'major_radius'?");
  expect_spec_error(R"({"type":"noise","amplitude":0.1,"frequency":2,"octave":3})", false,
                    "bump.octave", "did you mean 'octaves'?");
  expect_spec_error(R"({"type":"torsu","major_radius":1,"minor_radius":0.4})", true, "surface.type",
                    "did you mean 'torus'?");
  // The British spellings of before (issue 16: American throughout, as GL and glTF) are
  // refused with the new name.
  CHECK_THAT(
      scene_error(
          R"({"camera":{"view":[]},"objects":[],"lights":[{"position":[0,0,1],"colour":[1,1,1]}]})"),
      Catch::StartsWith(
          "scene.lights[0].colour | unknown field in 'lights[0]'; did you mean 'color'?"));
  // Optional fields count as known, so a misspelt one is matched to them too.
  CHECK_THAT(
      scene_error(
          R"({"camera":{"view":[]},"objects":[{"surface":{"type":"plane"},"material":{"albedoo":[1,0,0]}}]})"),
      Catch::StartsWith("scene.objects[0].material.albedoo | unknown field in 'material'; did you "
                        "mean 'albedo'?") &&
          Catch::Contains("texture"));
  // Nothing near: no guess.
  try {
    make_surface(R"({"type":"sphere","color":1})");
    FAIL("accepted");
  } catch (const SpecError& e) {
    CHECK_THAT(e.what(),
               Catch::Contains("surface.radius: missing") && !Catch::Contains("did you mean"));
  }
}

TEST_CASE("Integer fields are range-checked before they are converted", "[spec][issue15]") {
  // Issue 15.8: [4294967297, 3] rendered, as get<int>() ran before the check (4294967297 → 1).
  const std::string pre =
      R"({"camera":{"view":[]},"objects":[{"surface":{"type":"plane"},"resolution":)";
  CHECK(scene_error(pre + "[4294967297, 3]}]}") ==
        "scene.objects[0].resolution[0] | must be from 1 to 4096, got 4294967297");
  CHECK(scene_error(pre + "[3, 18446744073709551615]}]}") ==
        "scene.objects[0].resolution[1] | must be from 1 to 4096, got 18446744073709551615");
  CHECK(scene_error(pre + "[-4294967295, 3]}]}") ==
        "scene.objects[0].resolution[0] | must be from 1 to 4096, got -4294967295");
  CHECK(scene_error(pre + "18446744073709551615}]}") ==
        "scene.objects[0].resolution | must be from 1 to 4096, got 18446744073709551615");
  CHECK(scene_error(pre + "[2.5, 3]}]}")
            .rfind("scene.objects[0].resolution[0] | expected a whole number", 0) == 0);
  CHECK(scene_error(pre + "[4096, 1]}]}") == "no error");
  expect_spec_error(R"({"type":"noise","amplitude":0.1,"frequency":2,"seed":4294967296})", false,
                    "bump.seed", "must be from 0 to 4294967295, got 4294967296");
  expect_spec_error(
      R"({"type":"noise","amplitude":0.1,"frequency":2,"octaves":18446744073709551615})", false,
      "bump.octaves", "got 18446744073709551615");
}

TEST_CASE("Files in a scene resolve against the scene file's folder", "[spec][issue15]") {
  // Issue 15.4: paths resolved against the working directory. A file's relative paths are
  // relative to the file (pbrt, Mitsuba, glTF); inline JSON keeps the working directory.
  TempDir dir;
  std::filesystem::create_directories(dir.path / "scenes" / "assets");
  std::filesystem::copy_file(std::string(WRINKLE_TEST_DATA) + "/cube.obj",
                             dir.path / "scenes" / "assets" / "cube.obj");
  std::filesystem::copy_file(std::string(WRINKLE_TEST_DATA) + "/top_left_white.png",
                             dir.path / "scenes" / "assets" / "h.png");
  const std::string scene =
      R"({"camera":{"view":[]},"objects":[{"surface":{"type":"subdivision","mesh":"assets/cube.obj"},
    "bump":{"type":"image","path":"assets/h.png","amplitude":0.01},"material":{"texture":{"path":"assets/h.png"}}}],
    "environment":{"type":"lat-long","path":"assets/h.png"}})";
  write_text(dir.path / "scenes" / "a.json", scene);
  const Scene s = make_scene(read_spec_file(dir.path / "scenes" / "a.json"));
  CHECK(s.world.objects[0].surface.face_count() == 6);
  CHECK(s.world.objects[0].material.texture != nullptr);
  // Inline, the same JSON looks in the working directory, and the error names the JSON path,
  // the resolved file and what it was relative to.
  try {
    make_scene(scene);
    FAIL("inline JSON found files relative to a folder it does not know");
  } catch (const ImageError& e) {  // the environment is read first
    CHECK_THAT(e.what(), Catch::StartsWith("scene.environment.path: assets/h.png: cannot open") &&
                             Catch::Contains("relative to the working directory"));
  }
  try {
    make_scene(
        R"({"camera":{"view":[]},"objects":[{"surface":{"type":"subdivision","mesh":"assets/cube.obj"}}]})");
    FAIL("inline JSON found a mesh relative to a folder it does not know");
  } catch (const MeshError& e) {
    CHECK_THAT(e.what(),
               Catch::StartsWith("scene.objects[0].surface.mesh: assets/cube.obj: cannot open") &&
                   Catch::Contains("relative to the working directory"));
  }
  // A missing file beside the scene names the resolved path.
  write_text(dir.path / "scenes" / "b.json",
             R"({"camera":{"view":[]},"objects":[{"surface":{"type":"plane"},
    "bump":{"type":"normal_map","path":"missing.png"}}]})");
  try {
    make_scene(read_spec_file(dir.path / "scenes" / "b.json"));
    FAIL("a missing normal map was accepted");
  } catch (const ImageError& e) {
    const std::string resolved = (dir.path / "scenes" / "missing.png").string();
    CHECK_THAT(e.what(),
               Catch::StartsWith("scene.objects[0].bump.path: " + resolved + ": cannot open") &&
                   Catch::Contains("'missing.png' relative to the spec file's folder"));
  }
  // Absolute paths are used as they are; spec files for surfaces and bumps resolve the same way.
  write_text(dir.path / "scenes" / "surface.json",
             R"({"type":"subdivision","mesh":"assets/cube.obj","scheme":"catmull-clark"})");
  const std::string at_surface =
      std::string("@").append((dir.path / "scenes" / "surface.json").string());
  CHECK(make_surface_set(read_spec_argument(at_surface)).face_count() == 6);
  write_text(dir.path / "scenes" / "bump.json",
             R"({"type":"image","path":")" + (dir.path / "scenes" / "assets" / "h.png").string() +
                 R"(","amplitude":1})");
  const std::string at_bump = std::string("@").append((dir.path / "scenes" / "bump.json").string());
  CHECK(make_displacement(read_spec_argument(at_bump)) != nullptr);
}

TEST_CASE("Scene keys are the C++ field names: reflectivity, not amount", "[spec][issue16]") {
  const auto scene = [](const std::string& reflection) {
    return make_scene(R"({"camera":{"view":[]},"objects":[{"surface":{"type":"plane"},
      "material":{"reflection":{"type":"environment",)" +
                      reflection + "}}}]}");
  };
  CHECK(scene(R"("reflectivity":0.25)").world.objects[0].material.reflectivity == 0.25);
  CHECK(scene(R"("gloss":2)").world.objects[0].material.reflectivity == 1.0);  // the default
  CHECK_THROWS_MATCHES(scene(R"("amount":0.25)"), SpecError,
                       Catch::Matchers::Predicate<SpecError>([](const SpecError& e) {
                         return e.field() == "scene.objects[0].material.reflection.amount" &&
                                e.detail().find("'reflectivity'") != std::string::npos;
                       }));
}

TEST_CASE("A scene's framebuffer_srgb encodes what it renders", "[spec][srgb][issue19]") {
  const auto pixel = [](const std::string& srgb) {
    const Scene s = make_scene(
        R"({"camera":{"view":[]},"objects":[],"settings":{"width":4,"height":4,
          "clear":[0.5,0.5,0.5,0.5])" +
        srgb + "}}");
    const Image img = render(s);
    return std::array<long, 4>{
        std::lround(img.at(1, 1, 0) * 255), std::lround(img.at(1, 1, 1) * 255),
        std::lround(img.at(1, 1, 2) * 255), std::lround(img.at(1, 1, 3) * 255)};
  };
  CHECK(pixel("") == std::array<long, 4>{128, 128, 128, 128});
  CHECK(pixel(R"(,"framebuffer_srgb":true)") == std::array<long, 4>{188, 188, 188, 128});
  CHECK_THROWS_AS(pixel(R"(,"framebuffer_srgb":1)"), SpecError);
  // MSAA and supersampling: the counts GL offers, and not both at once.
  CHECK(pixel(R"(,"samples":4)") == pixel(""));  // a flat interior pixel: one fragment
  CHECK(pixel(R"(,"supersample":3)") == pixel(""));
  CHECK_THROWS_AS(pixel(R"(,"samples":3)"), SpecError);
  CHECK_THROWS_AS(pixel(R"(,"samples":16)"), SpecError);
  CHECK_THROWS_AS(pixel(R"(,"supersample":0)"), SpecError);
  CHECK_THROWS_AS(pixel(R"(,"supersample":2,"samples":4)"), SpecError);
}
