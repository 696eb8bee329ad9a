// 16 — A glTF asset in, rendered as an engine would, beside the exact displacement. The program
// makes the asset itself, as `wrinkle export` does: the UV sphere tessellated 64 × 32 (welded,
// MikkTSpace tangents) and the normal map of a wave bump baked against that mesh's own frame
// (exact normals, 512², 8 bits), written as a .glb (write_gltf). Left: the .glb read back
// (make_gltf_scene: the map decoded in the interpolated per-corner frame, the first-order
// normal: what an engine draws). Middle: the analytic sphere with the same bump truly displaced.
// Right: their difference (×4): the map's quantization and the mesh's facets inside, and the
// silhouette, which no normal map changes.
#include <algorithm>
#include <cmath>

#include "../gallery.hpp"

using namespace gallery;

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  const SurfacePtr sphere = make_surface(R"({"type":"sphere","radius":1})");
  const DisplacementPtr bump =
      make_displacement(R"({"type":"waves","amplitude":0.02,"fu":10,"fv":5})");
  const SurfaceSet ball_set = single_face(sphere);
  TessellateOptions to;
  to.resolution = 64, to.resolution_v = 32;
  Tessellation t = tessellate(ball_set, to);
  t.mesh.corner_tangents = mikktspace_tangents(t.mesh);
  AtlasBakeOptions bo;
  bo.size = 512;
  GltfExport file;
  file.mesh = t.mesh;
  file.normal_map = bake_atlas(ball_set, bump, t, bo).map;
  file.base_color = Vec4(0.55, 0.7, 0.9, 1);
  const std::string glb = a.out + "/16_gltf_asset.glb";
  write_gltf(glb, file);

  // One camera and light for both: the asset's own material (Blinn-Phong from its
  // metallic-roughness), the exact sphere given the same lobes.
  const Mat4 view = translate(Vec3(0, 0, -3.4)) * rotate(0, -70),
             proj = perspective(40, 1, 0.5, 10);
  RenderSettings s = display_settings();
  s.width = s.height = a.size;
  s.clear = Vec4(0.08, 0.08, 0.1, 0);
  const std::vector<Light> lights = {{Vec3(3, 3, 4), Vec3(1, 1, 1), false}};
  Scene asset = make_gltf_scene(glb);
  asset.world.lights = lights;
  const Image mapped = render(asset.world, view, proj, s);
  World exact;
  RenderObject ball;
  ball.surface = ball_set;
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
       "Left: a .glb made here (64 x 32 UV sphere, a 512 x 512 normal map of the exact normal "
       "baked against the mesh's own frame) read back and decoded in its MikkTSpace frame. Middle: "
       "the analytic sphere truly "
       "displaced by the same bump. Right: |difference| x 4.",
       {{"mean |diff| mapped / no bump", fmt("%.4f", diff) + " / " + fmt("%.4f", diff_smooth)},
        {"asset", "16_gltf_asset.glb"}});
  return check.exit_code(a);
} catch (const std::exception& e) {
  std::fprintf(stderr, "16_gltf_asset: error: %s\n", e.what());
  return 1;
}
