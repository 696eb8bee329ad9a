// OBJ + MTL assets (issue 17, point 4): usemtl groups, Kd/Ks/Ns/d, map_Kd, bump -bm, norm.
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>
#include <unistd.h>

#include "test_common.hpp"

using namespace wrinkle;

namespace {

// A fresh folder for one test's files.
std::filesystem::path folder(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("wrinkle_obj_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

void text(const std::filesystem::path& p, const std::string& s) { std::ofstream(p) << s; }

// Two unit squares side by side in z = 0 facing +z, x in [−1, 0] (material a) and [0, 1]
// (material b), vt = the corner's (x mod 1, y) (OBJ's bottom-left origin).
const char* kTwoSquares =
    "mtllib two.mtl\n"
    "v -1 0 0\nv 0 0 0\nv 0 1 0\nv -1 1 0\nv 1 0 0\nv 1 1 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 1\n"
    "usemtl a\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"
    "usemtl b\nf 2/1/1 5/2/1 6/3/1 3/4/1\n";

}  // namespace

TEST_CASE("MTL files: colors, texture options, bump multipliers, errors naming file and line",
          "[mtl][issue17]") {
  const auto d = folder("parse");
  text(d / "m.mtl",
       "# comment\nnewmtl red\nKd 0.5 0.25 1\nKs 0.2\nNs 64\nd 0.5\nKa 1 1 1\n"
       "map_Kd -o 0.25 0.5 -s 2 3 albedo map.png\n"
       "bump -bm 0.05 -clamp on h.png\nnorm n.png\nnewmtl plain\n");
  const std::vector<MtlMaterial> m = read_mtl((d / "m.mtl").string());
  REQUIRE(m.size() == 2);
  CHECK(m[0].name == "red");
  CHECK(m[0].line == 2);
  CHECK((m[0].Kd - Vec3(0.5, 0.25, 1)).norm() == 0);
  CHECK((m[0].Ks - Vec3(0.2, 0.2, 0.2)).norm() == 0);  // one number: gray
  CHECK(m[0].Ns == 64);
  CHECK(m[0].d == 0.5);
  REQUIRE(m[0].map_Kd);
  CHECK(m[0].map_Kd->file == "albedo map.png");  // names may hold spaces
  CHECK((m[0].map_Kd->transform.apply(Vec2(1, 1)) - Vec2(2.25, 3.5)).norm() == 0);
  REQUIRE(m[0].bump);
  CHECK(m[0].bump->bump_multiplier == 0.05);
  CHECK(m[0].bump->clamp);
  REQUIRE(m[0].norm);
  CHECK(m[0].unsupported == std::vector<std::string>{"Ka"});
  CHECK(!m[1].map_Kd);
  text(d / "bad.mtl", "newmtl x\nmap_Kd -q 1 a.png\n");
  CHECK_THROWS_WITH(read_mtl((d / "bad.mtl").string()),
                    Catch::Contains("bad.mtl:2") && Catch::Contains("unknown option '-q'"));
  text(d / "bad2.mtl", "Kd 1 1 1\n");
  CHECK_THROWS_WITH(read_mtl((d / "bad2.mtl").string()),
                    Catch::Contains("bad2.mtl:1") && Catch::Contains("before any newmtl"));
  text(d / "bad3.mtl", "newmtl x\nmap_Kd -bm 2 a.png\n");
  CHECK_THROWS_WITH(read_mtl((d / "bad3.mtl").string()),
                    Catch::Contains("-bm is an option of bump"));
  std::filesystem::remove_all(d);
}

TEST_CASE("An OBJ's usemtl groups become objects with their MTL materials, textures upright",
          "[mtl][issue17]") {
  const auto d = folder("scene");
  text(d / "two.obj", kTwoSquares);
  text(d / "two.mtl",
       "newmtl a\nKd 1 1 1\nmap_Kd tex.png\nnewmtl b\nKd 0.5 0.25 0.125\nKs 0.5 0.5 0.5\nNs 10\n");
  // 2 × 2 texels, row 0 at the bottom: red bottom left, green bottom right, blue top left,
  // white top right.
  Image tex(2, 2, 3);
  const Vec3 colors[4] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)};
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c) tex.at(k % 2, k / 2, c) = static_cast<float>(colors[k][c]);
  write_png((d / "tex.png").string(), tex);
  Scene sc = make_obj_scene(d / "two.obj");
  REQUIRE(sc.world.objects.size() == 2);
  const Material& b = sc.world.objects[1].material;
  CHECK((b.albedo - Vec3(0.5, 0.25, 0.125)).norm() == 0);
  CHECK(b.specular == 0.5);
  CHECK(b.shininess == 10);
  CHECK(!b.texture);
  REQUIRE(sc.world.objects[0].material.texture);
  // Straight at square a, lit head-on, no specular or ambient: the color is the texel.
  sc.view = look_at(Vec3(-0.5, 0.5, 2), Vec3(-0.5, 0.5, 0), Vec3(0, 1, 0));
  sc.world.lights = {Light{Vec3(0, 0, 1), Vec3(1, 1, 1), true}};
  sc.settings.ambient = 0;
  sc.settings.width = sc.settings.height = 64;
  sc.world.objects[0].material.sampler.filter = Filter::nearest;
  const Image img = render(sc);
  const auto at = [&](int x, int y) -> Vec3 { return img.texel(x, y).head<3>(); };
  CHECK((at(26, 26) - colors[0]).norm() < 1e-6);  // bottom left: red
  CHECK((at(38, 26) - colors[1]).norm() < 1e-6);
  CHECK((at(26, 38) - colors[2]).norm() < 1e-6);
  CHECK((at(38, 38) - colors[3]).norm() < 1e-6);
  std::filesystem::remove_all(d);
}

TEST_CASE("OBJ bump maps honor -bm, norm maps are normal maps, missing files are errors",
          "[mtl][issue17]") {
  const auto d = folder("bump");
  text(d / "two.obj", kTwoSquares);
  Image gray(4, 4, 1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) gray.at(x, y, 0) = 0.6f;  // 153 / 255 in 8 bits
  write_png((d / "h.png").string(), gray);
  Image flat(2, 2, 3);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) flat.at(x, y, 0) = flat.at(x, y, 1) = 0.5f, flat.at(x, y, 2) = 1;
  write_png((d / "n.png").string(), flat);
  text(d / "two.mtl", "newmtl a\nbump -bm 0.25 h.png\nnewmtl b\nnorm n.png\n");
  const Scene sc = make_obj_scene(d / "two.obj");
  REQUIRE(sc.world.objects.size() == 2);
  const RenderObject& a = sc.world.objects[0];
  REQUIRE(a.bump);
  CHECK(a.bump->type() == "image");
  // d = -bm · h, h = 153/255 (the PNG's 8 bits), wherever the square is evaluated.
  const DisplacementPtr ba = a.surface.bump_for_face(a.bump, 0);
  // Images hold floats: the texel is float(153 / 255).
  CHECK(ba->eval(0.25, 0.25).d == Approx(0.25 * static_cast<float>(153 / 255.0)).epsilon(1e-12));
  REQUIRE(sc.world.objects[1].bump);
  CHECK(sc.world.objects[1].bump->type() == "normal_map");
  // A missing texture, a missing MTL and an unknown material: errors naming them.
  text(d / "two.mtl", "newmtl a\nmap_Kd gone.png\nnewmtl b\n");
  CHECK_THROWS_WITH(make_obj_scene(d / "two.obj"),
                    Catch::Contains("two.mtl:1 (a)") && Catch::Contains("gone.png"));
  text(d / "two.mtl", "newmtl a\n");
  CHECK_THROWS_WITH(make_obj_scene(d / "two.obj"),
                    Catch::Contains("usemtl b") && Catch::Contains("no such material"));
  std::filesystem::remove(d / "two.mtl");
  CHECK_THROWS_WITH(make_obj_scene(d / "two.obj"),
                    Catch::Contains("two.mtl") && Catch::Contains("cannot open"));
  std::filesystem::remove_all(d);
}
