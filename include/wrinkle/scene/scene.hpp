// wrinkle/scene/scene.hpp — scenes from JSON: camera, lights, environment and objects with
// their materials, rendered by raster/renderer.hpp.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "wrinkle/raster/renderer.hpp"
#include "wrinkle/scene/spec.hpp"

namespace wrinkle {
inline namespace scene {

/// A scene to render (raster/renderer.hpp), from JSON:
///   {"camera": {"view": [TRANSFORM…] | "look_at": {"eye": [x,y,z], "center": […], "up": […] (0,0,1)},
///               "fovy": 40, "near": 0.5, "far": 100},
///    "lights": [{"position": [x,y,z] (eye space), "color": [1,1,1], "directional": false,
///                "shadow": false (a shadow map: Light::shadow), "shadow_map_size": 2048}],
///    "environment": ENV,
///    "objects": [{"surface": SPEC, "bump": SPEC, "model": [TRANSFORM…], "resolution": 32 | [N_u, N_v],
///                 "displace": false (true displacement: vertices moved to p + d n),
///                 "material": MATERIAL}
///                | {"gltf": "model.glb", "model": [TRANSFORM…], "resolution": 1}
///                | {"obj": "model.obj", "model": [TRANSFORM…], "resolution": 1}],
///    "settings": {"width": 256, "height": 256, "clear": [r,g,b(,a)], "ambient": 0.1, "cull_back": true,
///                 "background": "clear" | "environment", "sort_translucent": true,
///                 "target": "rgba8" | "float", "framebuffer_srgb": false (GL_FRAMEBUFFER_SRGB
///                 on an sRGB RGBA8 target: RenderSettings), "samples": 1 | 2 | 4 | 8 (MSAA),
///                 "supersample": 1 (K: the K × K supersampled reference),
///                 "specular_aa": "none" | "toksvig" | "footprint" (the materials' default:
///                 Material::specular_aa), "threads": 0 (all)}}
/// MATERIAL: {"shading": "blinn-phong" | "phong" | "lambert", "albedo": [r,g,b] (0.8 gray),
///            "specular": 0, "shininess": 32, "bump": "exact" | "first-order" | "surface-gradient" | "none",
///            "texture": {"path": "albedo.png", "wrap": "repeat", "filter": "trilinear" | "bilinear" | "nearest",
///                        "srgb": false},
///            "solid": {"field": SOLID (as in the solid bump), "colors": [[r,g,b], [r,g,b]]},
///            "reflection": {"type": "environment" | "capture" | "planar-mirror", "reflectivity": 1, "gloss": 0,
///                           "environment": ENV (environment; else the scene's),
///                           "size": 128, "box": {"min": […], "max": […]} (capture: box-projected),
///                           "near": 0, "far": 0 (capture: clip planes; 0 derives them from the
///                           scene's bounds, far 1 % beyond the farthest object, near = far · 1e-5)},
///            "opacity": 1, "blend": {"func": "SRC_ALPHA,ONE_MINUS_SRC_ALPHA", "equation": "ADD",
///                                    "constant": [r,g,b,a]}, "depth_write": false,
///            "bump_terminator": false (Conty Estevez et al. 2019: Material::bump_terminator),
///            "specular_aa": "none" | "toksvig" | "footprint" (default: the settings'),
///            "specular_aa_variance": 1 (Material::specular_aa_variance)}
/// ENV: {"type": "lat-long" | "sphere-map", "path": "env.exr"} or
///      {"type": "cube-map", "faces": [+X, −X, +Y, −Y, +Z, −Z paths], "box": {…}, "center": [x,y,z]}
/// TRANSFORM is {"translate": [x,y,z]}, {"rotate_x" | "rotate_y" | "rotate_z": degrees} or
/// {"scale": s | [sx,sy,sz]}; a list multiplies left to right (M = T0 · T1 · …, so the last acts
/// first, as successive glRotate/glTranslate calls). Relative file paths resolve against
/// `folder` (make_scene(read_spec_file("scenes/a.json")) reads them beside the scene file);
/// inline JSON with an empty folder reads them from the working directory. Errors name the
/// JSON path ("scene.objects[1].material.albedo[2]"); a degenerate camera (eye = center, up
/// parallel to the view direction) is a SpecError at "scene.camera.look_at.center" or ".up".
///
/// glTF objects (scene/gltf.hpp) bring in every triangle primitive of the file's scene as an
/// object with its material: Blinn-Phong with Kd = baseColor · (1 − metallic) (times the
/// base-color texture, sRGB, through KHR_texture_transform), shininess s = 2/α² − 2 for
/// α = roughness² (1 … 10⁴), Ks = F0 (s + 8)/8 with F0 = 0.04 (1 − metallic) + metallic ·
/// mean(baseColor); alphaMode BLEND draws with opacity baseColor.a; a normalTexture is the
/// object's bump (a normal map in the MikkTSpace frame, glTF's scale applied), drawn with the
/// first-order normal (Mikkelsen's recipe; the exact normal of p + 0·n on a mesh is the facet's). A scene with glTF
/// objects may leave out "camera": the first glTF camera is used (its aspect ratio sets the
/// width unless settings give one; an infinite far plane ends just beyond the bounds), else a
/// 40° camera framing the bounds from the front (+Z) and a little above, +Y up. glTF lights
/// join the scene's at 683 lm/W (directional: color · lux / 683; point and spot: color ·
/// candela / 683 / d², d the distance to the center of the bounds; spot cones are not drawn). With no light at all, one
/// directional light shines from behind the viewer's left shoulder.
struct Scene {
  World world;  ///< objects, lights, environment: what render() draws
  Mat4 view = Mat4::Identity();
  double fovy = 40, near = 0.5, far = 100;
  RenderSettings settings;
  /// What the scene's files hold that is not drawn (a glTF material's occlusion texture, a
  /// spot light's cone), one line each naming the file and where: for the user to see.
  std::vector<std::string> notes;
  /// gluPerspective for the settings' aspect ratio.
  Mat4 projection() const;
};
Scene make_scene(std::string_view json, const std::filesystem::path& folder = {});
Scene make_scene(const SpecSource& spec);
/// A glTF file (.gltf, .glb) as a scene: {"objects": [{"gltf": file}]}, with the file's first
/// camera or one framing its bounds, and its lights or a default one.
Scene make_gltf_scene(const std::filesystem::path& file);
/// An OBJ file as a scene: {"objects": [{"obj": file}]}, one object per usemtl group with its
/// MTL material (scene/mtl.hpp), a camera framing its bounds and a default light.
Scene make_obj_scene(const std::filesystem::path& file);
/// Renders a scene (render() with its camera).
Image render(const Scene& scene, RenderStats* stats = nullptr);

}  // namespace scene
}  // namespace wrinkle
