// 16 — A glTF asset in, rendered as an engine would, beside the exact displacement. The program
// makes the asset itself: a 64 × 32 UV-sphere mesh with normals and UVs, and the normal map of
// a wave bump baked from the analytic sphere (exact normals, 8 bits), written as a .glb with
// tinygltf. Left: the .glb read back (make_gltf_scene: MikkTSpace tangents, the map decoded in
// the interpolated per-corner frame, the first-order normal: what an engine draws). Middle: the analytic sphere with the same bump truly
// displaced. Right: their difference (×4): the map's quantization and the mesh's facets inside,
// and the silhouette, which no normal map changes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <tiny_gltf.h>

#include "../gallery.hpp"

using namespace gallery;

namespace {

int add_view(tinygltf::Model& m, const void* data, std::size_t bytes) {
  tinygltf::Buffer& b = m.buffers[0];
  while (b.data.size() % 4) b.data.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0, v.byteOffset = b.data.size(), v.byteLength = bytes;
  b.data.resize(b.data.size() + bytes);
  std::memcpy(b.data.data() + v.byteOffset, data, bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int add_accessor(tinygltf::Model& m, const std::vector<float>& x, int type) {
  tinygltf::Accessor a;
  a.bufferView = add_view(m, x.data(), x.size() * 4);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = x.size() / static_cast<std::size_t>(type);
  if (type == TINYGLTF_TYPE_VEC3) a.minValues = {-1, -1, -1}, a.maxValues = {1, 1, 1};
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

// The sphere as a glTF file: vertices on the (u, v) grid (the seam column doubled), glTF's
// TEXCOORD_0 = (u, 1 − v), and the baked map as its material's normal texture.
void write_asset(const std::string& path, const Surface& sphere, const Image& map, int nu, int nv) {
  std::vector<float> p, n, t;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double u = static_cast<double>(i) / nu, v = static_cast<double>(j) / nv;
      const SurfaceSample s = sphere.eval(u, v);
      const Vec3 nn = sphere.frame(u, v).n;
      for (int k = 0; k < 3; ++k)
        p.push_back(static_cast<float>(s.p[k])), n.push_back(static_cast<float>(nn[k]));
      t.push_back(static_cast<float>(u)), t.push_back(static_cast<float>(1 - v));
    }
  std::vector<std::uint32_t> idx;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const auto a = static_cast<std::uint32_t>(j * (nu + 1) + i), b = a + 1,
                 c = a + static_cast<std::uint32_t>(nu + 1), d = c + 1;
      idx.insert(idx.end(), {a, b, d, a, d, c});  // counter-clockwise seen from outside
    }
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "wrinkle gallery 16";
  m.buffers.resize(1);
  tinygltf::Primitive pr;
  pr.mode = TINYGLTF_MODE_TRIANGLES;
  pr.attributes["POSITION"] = add_accessor(m, p, TINYGLTF_TYPE_VEC3);
  pr.attributes["NORMAL"] = add_accessor(m, n, TINYGLTF_TYPE_VEC3);
  pr.attributes["TEXCOORD_0"] = add_accessor(m, t, TINYGLTF_TYPE_VEC2);
  tinygltf::Accessor ia;
  ia.bufferView = add_view(m, idx.data(), idx.size() * 4);
  ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  ia.type = TINYGLTF_TYPE_SCALAR;
  ia.count = idx.size();
  m.accessors.push_back(ia);
  pr.indices = static_cast<int>(m.accessors.size()) - 1;
  pr.material = 0;
  m.meshes.resize(1);
  m.meshes[0].primitives.push_back(pr);
  tinygltf::Image im;  // 8-bit RGB, rows top to bottom (wrinkle's row 0 is the bottom)
  im.width = map.width(), im.height = map.height(), im.component = 3, im.bits = 8;
  im.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  im.mimeType = "image/png";
  for (int y = map.height() - 1; y >= 0; --y)
    for (int x = 0; x < map.width(); ++x)
      for (int c = 0; c < 3; ++c)
        im.image.push_back(static_cast<unsigned char>(
            std::lround(std::clamp(static_cast<double>(map.at(x, y, c)), 0.0, 1.0) * 255)));
  m.images.push_back(im);
  tinygltf::Texture tex;
  tex.source = 0;
  m.textures.push_back(tex);
  tinygltf::Material mat;
  mat.pbrMetallicRoughness.baseColorFactor = {0.55, 0.7, 0.9, 1};
  mat.pbrMetallicRoughness.metallicFactor = 0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.5;
  mat.normalTexture.index = 0;
  m.materials.push_back(mat);
  m.nodes.resize(1);
  m.nodes[0].mesh = 0;
  m.scenes.resize(1);
  m.scenes[0].nodes = {0};
  m.defaultScene = 0;
  tinygltf::TinyGLTF w;
  if (!w.WriteGltfSceneToFile(&m, path, true, true, false, true))
    throw std::runtime_error(path + ": could not be written");
}

}  // namespace

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  const SurfacePtr sphere = make_surface(R"({"type":"sphere","radius":1})");
  const DisplacementPtr bump =
      make_displacement(R"({"type":"waves","amplitude":0.02,"fu":10,"fv":5})");
  BakeOptions bo;
  bo.width = 512, bo.height = 256, bo.method = NormalMethod::exact;
  const Image map = bake_normal_map(*sphere, bump, bo);
  const std::string glb = a.out + "/16_gltf_asset.glb";
  write_asset(glb, *sphere, map, 64, 32);

  // One camera and light for both: the asset's own material (Blinn-Phong from its
  // metallic-roughness), the exact sphere given the same lobes.
  const Mat4 view = translate(Vec3(0, 0, -3.4)) * rotate(0, -70),
             proj = perspective(40, 1, 0.5, 10);
  RenderSettings s;
  s.width = s.height = a.size;
  s.clear = Vec4(0.08, 0.08, 0.1, 0);
  const std::vector<Light> lights = {{Vec3(3, 3, 4), Vec3(1, 1, 1), false}};
  Scene asset = make_gltf_scene(glb);
  asset.world.lights = lights;
  const Image mapped = render(asset.world, view, proj, s);
  World exact;
  RenderObject ball;
  ball.surface = single_face(sphere);
  ball.bump = bump;
  ball.material = asset.world.objects[0].material;
  ball.displace = true;
  ball.resolution = 256, ball.resolution_v = 128;
  exact.objects.push_back(ball);
  exact.lights = lights;
  const Image displaced = render(exact, view, proj, s);
  exact.objects[0].bump.reset();
  exact.objects[0].displace = false;
  exact.objects[0].resolution = 64, exact.objects[0].resolution_v = 32;
  const Image smooth = render(exact, view, proj, s);

  // Inside both silhouettes (and their neighbors): the mean |difference| of the shading.
  const auto covered = [](const Image& img, int x, int y) { return img.at(x, y, 3) > 0.5f; };
  double diff = 0, diff_smooth = 0;
  int both = 0;
  for (int y = 1; y + 1 < a.size; ++y)
    for (int x = 1; x + 1 < a.size; ++x) {
      bool deep = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          deep = deep && covered(mapped, x + dx, y + dy) && covered(displaced, x + dx, y + dy);
      if (!deep) continue;
      ++both;
      for (int k = 0; k < 3; ++k) {
        diff += std::abs(mapped.at(x, y, k) - displaced.at(x, y, k));
        diff_smooth += std::abs(smooth.at(x, y, k) - displaced.at(x, y, k));
      }
    }
  diff /= 3.0 * std::max(both, 1);
  diff_smooth /= 3.0 * std::max(both, 1);
  Checks check;
  check(asset.world.objects.size() == 1 && asset.world.objects[0].bump,
        "the .glb came back as one object with its normal map as the bump");
  check(diff < 0.35 * diff_smooth,
        "the normal-mapped asset is much closer to the displaced sphere than no bump: mean "
        "|difference| " +
            fmt("%.4f", diff) + " vs " + fmt("%.4f", diff_smooth));
  save(a, "16_gltf_asset", hstack({mapped, displaced, difference(mapped, displaced, 4)}),
       "A glTF asset: normal map vs exact displacement",
       "Left: a .glb made here (64 x 32 UV sphere, a 512 x 256 normal map baked from the exact "
       "normal) read back and decoded in its MikkTSpace frame. Middle: the analytic sphere truly "
       "displaced by the same bump. Right: |difference| x 4.",
       {{"mean |diff| mapped / no bump", fmt("%.4f", diff) + " / " + fmt("%.4f", diff_smooth)},
        {"asset", "16_gltf_asset.glb"}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "16_gltf_asset: error: %s\n", e.what());
  return 1;
}
