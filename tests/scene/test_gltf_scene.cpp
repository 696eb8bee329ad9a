// glTF materials, cameras and lights, and glTF files as scenes (issue 17, point 3).
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <catch2/catch.hpp>
#include <tiny_gltf.h>
#include <unistd.h>

#include "gltf_builder.hpp"
#include "test_common.hpp"

using namespace wrinkle;

namespace {

// A 2 × 2 RGB image, rows top to bottom as in the file.
tinygltf::Image image(const std::array<std::array<unsigned char, 3>, 4>& texels) {
  tinygltf::Image im;
  im.width = im.height = 2;
  im.component = 3;
  im.bits = 8;
  im.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  im.mimeType = "image/png";
  for (const auto& t : texels) im.image.insert(im.image.end(), t.begin(), t.end());
  return im;
}

// The unit square [−1, 1]² in z = 0 facing +z, uv = ((x + 1)/2, (1 − y)/2): the image upright
// (its top row at y = 1), with material 0: a 2 × 2 base-color texture, red top left, green top
// right, blue bottom left, white bottom right, nearest filtering.
tinygltf::Model textured_square() {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.resize(1);
  tinygltf::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.attributes["POSITION"] = test::add_floats(
      m, {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, -1, 0, 1, 1, 0, -1, 1, 0}, TINYGLTF_TYPE_VEC3);
  p.attributes["NORMAL"] = test::add_floats(
      m, {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, TINYGLTF_TYPE_VEC3);
  p.attributes["TEXCOORD_0"] =
      test::add_floats(m, {0, 1, 1, 1, 1, 0, 0, 1, 1, 0, 0, 0}, TINYGLTF_TYPE_VEC2);
  p.material = 0;
  m.meshes.resize(1);
  m.meshes[0].primitives.push_back(p);
  m.images.push_back(image({{{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}}}));
  tinygltf::Sampler s;
  s.minFilter = s.magFilter = TINYGLTF_TEXTURE_FILTER_NEAREST;
  m.samplers.push_back(s);
  tinygltf::Texture t;
  t.source = 0, t.sampler = 0;
  m.textures.push_back(t);
  tinygltf::Material mat;
  mat.pbrMetallicRoughness.baseColorTexture.index = 0;
  mat.pbrMetallicRoughness.metallicFactor = 0;
  mat.pbrMetallicRoughness.roughnessFactor = 1;
  m.materials.push_back(mat);
  m.nodes.resize(1);
  m.nodes[0].mesh = 0;
  m.scenes.resize(1);
  m.scenes[0].nodes = {0};
  m.defaultScene = 0;
  return m;
}

// The square seen straight on, lit head-on, no specular, no ambient: each pixel is its texel.
Image render_square_head_on(Scene& sc) {
  sc.view = look_at(Vec3(0, 0, 4), Vec3(0, 0, 0), Vec3(0, 1, 0));
  sc.world.lights[0] = Light{Vec3(0, 0, 1), Vec3(1, 1, 1), true};
  sc.world.objects[0].material.specular = 0;
  sc.settings.ambient = 0;
  sc.settings.width = sc.settings.height = 64;
  return render(sc);
}

tinygltf::Value number_array(std::initializer_list<double> x) {
  tinygltf::Value::Array a;
  for (const double v : x) a.emplace_back(v);
  return tinygltf::Value(a);
}

}  // namespace

TEST_CASE("glTF base-color textures come out upright: the file's top-left texel at the top left",
          "[gltf][issue17]") {
  const std::string glb = test::temp_path("square.glb");
  test::write_gltf(textured_square(), glb);
  Scene sc = make_gltf_scene(glb);
  REQUIRE(sc.world.objects.size() == 1);
  REQUIRE(sc.world.lights.size() == 1);  // the default light
  const Image img = render_square_head_on(sc);
  // Image row 0 is the bottom: (16, 48) is the top left quarter.
  const auto at = [&](int x, int y) -> Vec3 { return img.texel(x, y).head<3>(); };
  CHECK((at(16, 48) - Vec3(1, 0, 0)).norm() < 1e-6);  // red, top left
  CHECK((at(48, 48) - Vec3(0, 1, 0)).norm() < 1e-6);  // green, top right
  CHECK((at(16, 16) - Vec3(0, 0, 1)).norm() < 1e-6);  // blue, bottom left
  CHECK((at(48, 16) - Vec3(1, 1, 1)).norm() < 1e-6);  // white, bottom right
  std::filesystem::remove(glb);
}

TEST_CASE("KHR_texture_transform: the extension's example picks the lower-left quadrant",
          "[gltf][issue17]") {
  tinygltf::Model m = textured_square();
  tinygltf::Value::Object x;
  x["offset"] = number_array({0, 1});
  x["rotation"] = tinygltf::Value(1.57079632679);
  x["scale"] = number_array({0.5, 0.5});
  m.materials[0].pbrMetallicRoughness.baseColorTexture.extensions["KHR_texture_transform"] =
      tinygltf::Value(x);
  m.extensionsUsed.push_back("KHR_texture_transform");
  const std::string gltf = test::temp_path("transform.gltf");
  test::write_gltf(m, gltf);
  const GltfAsset a = read_gltf(gltf);
  REQUIRE(a.materials.size() == 1);
  REQUIRE(a.materials[0].base_color_texture);
  const TextureTransform& t = a.materials[0].base_color_texture->transform;
  // wrinkle's (s, t) has t = 0 at the bottom: the lower-left quadrant is [0, ½]². "Rotated
  // clockwise 90°": glTF uv (0, 0) (the image's top left) → (0, 1) · ½ + offset … by hand:
  // uv' = offset + R S uv, R = [[0, 1], [−1, 0]]: (0,0)→(0,1), (1,0)→(0,½), (1,1)→(½,½), (0,1)→(½,1);
  // in (s, t) = (u, 1 − v): (0,1)→(0,0), (1,1)→(0,½), (1,0)→(½,½), (0,0)→(½,0).
  const std::pair<Vec2, Vec2> corners[] = {{Vec2(0, 1), Vec2(0, 0)},
                                           {Vec2(1, 1), Vec2(0, 0.5)},
                                           {Vec2(1, 0), Vec2(0.5, 0.5)},
                                           {Vec2(0, 0), Vec2(0.5, 0)}};
  for (const auto& [in, out] : corners) {
    INFO("st " << in.transpose());
    CHECK((t.apply(in) - out).norm() < 1e-10);
  }
  std::filesystem::remove(gltf);
}

TEST_CASE("glTF materials map to the renderer's lobes, unsupported features are noted",
          "[gltf][issue17]") {
  tinygltf::Model m = textured_square();
  auto& pbr = m.materials[0].pbrMetallicRoughness;
  pbr.baseColorFactor = {0.5, 0.25, 1.0, 1.0};
  pbr.metallicFactor = 0.25;
  pbr.roughnessFactor = 0.5;
  m.materials[0].occlusionTexture.index = 0;
  const std::string glb = test::temp_path("material.glb");
  test::write_gltf(m, glb);
  const Scene sc = make_gltf_scene(glb);
  REQUIRE(sc.world.objects.size() == 1);
  const Material& mat = sc.world.objects[0].material;
  // By hand: Kd = base (1 − ¾… ) = base · 0.75; α = 0.25, s = 2/α² − 2 = 30;
  // F0 = 0.04 · 0.75 + 0.25 · mean(0.5, 0.25, 1) = 0.03 + 0.145833…; Ks = F0 · 38/8.
  CHECK((mat.albedo - Vec3(0.375, 0.1875, 0.75)).norm() < 1e-12);
  CHECK(mat.shininess == Approx(30).epsilon(1e-12));
  CHECK(mat.specular == Approx((0.03 + 0.25 * (1.75 / 3)) * 38 / 8).epsilon(1e-12));
  REQUIRE(mat.texture);
  CHECK(mat.sampler.filter == Filter::nearest);
  REQUIRE(sc.notes.size() == 1);
  CHECK_THAT(sc.notes[0], Catch::Contains("materials[0]") && Catch::Contains("occlusionTexture"));
  std::filesystem::remove(glb);
}

TEST_CASE("A missing glTF texture is an error naming the image, never a silent default",
          "[gltf][issue17]") {
  const std::string gltf = test::temp_path("missing.gltf");
  test::write_gltf(textured_square(), gltf);
  {  // the embedded image becomes a reference to a file that is not there
    std::ifstream in(gltf);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t a = text.find("data:image/png;base64,");
    REQUIRE(a != std::string::npos);
    text.replace(a, text.find('"', a) - a, "no_such_albedo.png");
    std::ofstream(gltf) << text;
  }
  CHECK_THROWS_WITH(make_gltf_scene(gltf), Catch::Contains("images[0]") &&
                                               Catch::Contains("no_such_albedo.png") &&
                                               Catch::Contains("materials[0]"));
  CHECK_NOTHROW(read_gltf(gltf));  // geometry alone needs no image
  std::filesystem::remove(gltf);
}

TEST_CASE("glTF cameras and KHR_lights_punctual lights place the scene's camera and lights",
          "[gltf][issue17]") {
  tinygltf::Model m = textured_square();
  tinygltf::Camera cam;
  cam.type = "perspective";
  cam.perspective.yfov = 0.5;
  cam.perspective.znear = 0.25;
  cam.perspective.zfar = 0;  // infinite
  cam.perspective.aspectRatio = 2;
  m.cameras.push_back(cam);
  m.nodes.resize(3);
  m.nodes[1].camera = 0;
  m.nodes[1].translation = {0, 0, 6};
  // A directional light rotated 90° about +x: it shines along −Z turned to +Y.
  tinygltf::Light light;
  light.type = "directional";
  light.color = {1, 0.5, 0.25};
  light.intensity = 2 * 683;  // lux: the renderer's 2 at 683 lm/W
  m.lights.push_back(light);
  tinygltf::Value::Object ext;
  ext["light"] = tinygltf::Value(0);
  m.nodes[2].extensions["KHR_lights_punctual"] = tinygltf::Value(ext);
  m.nodes[2].rotation = {std::sin(kPi / 4), 0, 0, std::cos(kPi / 4)};
  m.extensionsUsed.push_back("KHR_lights_punctual");
  m.scenes[0].nodes = {0, 1, 2};
  const std::string glb = test::temp_path("camera.glb");
  test::write_gltf(m, glb);
  const Scene sc = make_gltf_scene(glb);
  CHECK(sc.fovy == Approx(0.5 * 180 / kPi).epsilon(1e-12));
  CHECK(sc.near == 0.25);
  // The far plane just beyond the farthest corner: the square's corners are 6 away.
  CHECK(sc.far == Approx(6 * 1.01).epsilon(1e-9));
  CHECK(sc.settings.width == 2 * sc.settings.height);
  CHECK((sc.view * Vec4(0, 0, 6, 1) - Vec4(0, 0, 0, 1)).norm() < 1e-12);  // the eye at the node
  REQUIRE(sc.world.lights.size() == 1);  // the file's light, no default one
  const Light& l = sc.world.lights[0];
  CHECK(l.directional);
  // Rotating −Z by 90° about +x gives +Y: the light shines upward, so towards it is −Y.
  CHECK((l.position - Vec3(0, -1, 0)).norm() < 1e-12);
  CHECK((l.color - Vec3(2, 1, 0.5)).norm() < 1e-12);
  std::filesystem::remove(glb);
}

TEST_CASE("A glTF normal texture is the object's bump, with glTF's scale", "[gltf][issue17]") {
  // A constant map encoding (0.6, 0, 0.8) (rgb (204, 128, 230) rounds it): with scale 0 the map
  // is flat, with scale 1 it tilts the normal towards +u (+x here), with scale 2 further.
  double tilt[3];
  for (int k = 0; k < 3; ++k) {
    tinygltf::Model m = textured_square();
    m.images.push_back(
        image({{{204, 128, 230}, {204, 128, 230}, {204, 128, 230}, {204, 128, 230}}}));
    tinygltf::Texture t;
    t.source = 1;
    m.textures.push_back(t);
    m.materials[0].normalTexture.index = 1;
    m.materials[0].normalTexture.scale = k;
    const std::string glb = test::temp_path("normal" + std::to_string(k) + ".glb");
    test::write_gltf(m, glb);
    const Scene sc = make_gltf_scene(glb);
    const RenderObject& ob = sc.world.objects[0];
    REQUIRE(ob.bump);
    const int f = 0;
    const Vec3 n = displaced_normal(ob.surface.face(f), *ob.surface.bump_for_face(ob.bump, f), 0.25,
                                    0.25, NormalMethod::exact);
    tilt[k] = std::atan2(n.x(), n.z());
    std::filesystem::remove(glb);
  }
  const double a = (204 / 255.0) * 2 - 1, c = (230 / 255.0) * 2 - 1;
  CHECK(std::abs(tilt[0]) < 1e-12);
  CHECK(tilt[1] == Approx(std::atan2(a, c)).margin(1e-9));
  CHECK(tilt[2] == Approx(std::atan2(2 * a, c)).margin(1e-9));
}

TEST_CASE("A JPEG texture decodes upright like a PNG one, and a bad JPEG is refused",
          "[gltf][issue17]") {
  // The square's texture as a JPEG (tinygltf's writer, quality 100, no chroma subsampling:
  // each color within a few levels of 255 of the PNG's), moved from the embedded data URI to
  // a file beside the .gltf, where it can be damaged below.
  tinygltf::Model m = textured_square();
  m.images[0].mimeType = "image/jpeg";
  const std::string gltf = test::temp_path("jpeg.gltf"), jpg = test::temp_path("albedo.jpg");
  test::write_gltf(m, gltf);
  std::string bytes;
  {
    std::ifstream in(gltf);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string head = "data:image/jpeg;base64,";
    const std::size_t a = text.find(head);
    REQUIRE(a != std::string::npos);
    const std::size_t b = text.find('"', a);
    unsigned bits = 0;
    int count = 0;
    for (std::size_t i = a + head.size(); i < b && text[i] != '='; ++i) {
      const char c = text[i];
      const int x = c >= 'A' && c <= 'Z'   ? c - 'A'
                    : c >= 'a' && c <= 'z' ? c - 'a' + 26
                    : c >= '0' && c <= '9' ? c - '0' + 52
                    : c == '+'             ? 62
                                           : 63;
      bits = bits << 6 | static_cast<unsigned>(x), count += 6;
      if (count >= 8) bytes.push_back(static_cast<char>(bits >> (count - 8) & 0xFF)), count -= 8;
    }
    text.replace(a, b - a, std::filesystem::path(jpg).filename().string());
    std::ofstream(gltf) << text;
    std::ofstream(jpg, std::ios::binary) << bytes;
  }
  REQUIRE(bytes.substr(0, 2) == "\xFF\xD8");
  Scene sc = make_gltf_scene(gltf);
  const Image img = render_square_head_on(sc);
  const auto at = [&](int x, int y) -> Vec3 { return img.texel(x, y).head<3>(); };
  // sRGB-decoded: 4 levels in 255 near 0 or 1 are at most 0.016 in linear.
  CHECK((at(16, 48) - Vec3(1, 0, 0)).cwiseAbs().maxCoeff() < 0.02);  // red, top left
  CHECK((at(48, 48) - Vec3(0, 1, 0)).cwiseAbs().maxCoeff() < 0.02);  // green, top right
  CHECK((at(16, 16) - Vec3(0, 0, 1)).cwiseAbs().maxCoeff() < 0.02);  // blue, bottom left
  CHECK((at(48, 16) - Vec3(1, 1, 1)).cwiseAbs().maxCoeff() < 0.02);  // white, bottom right
  // A frame header declaring 20000 × 20000 is refused before anything is decoded.
  std::string huge = bytes;
  const std::size_t sof = huge.find("\xFF\xC0");
  REQUIRE(sof != std::string::npos);
  huge[sof + 5] = huge[sof + 7] = static_cast<char>(20000 >> 8);
  huge[sof + 6] = huge[sof + 8] = static_cast<char>(20000 & 0xFF);
  std::ofstream(jpg, std::ios::binary) << huge;
  CHECK_THROWS_WITH(make_gltf_scene(gltf), Catch::Contains("images[0]") &&
                                               Catch::Contains("20000 x 20000") &&
                                               Catch::Contains("16384 a side"));
  // Cut short, stb_image cannot decode it: an error naming the image, not a black texture.
  std::ofstream(jpg, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  CHECK_THROWS_WITH(make_gltf_scene(gltf),
                    Catch::Contains("images[0]") && Catch::Contains("not a valid JPEG"));
  std::filesystem::remove(gltf), std::filesystem::remove(jpg);
}
