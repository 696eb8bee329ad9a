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
///    "lights": [{"position": [x,y,z] (eye space), "color": [1,1,1], "directional": false}],
///    "environment": ENV,
///    "objects": [{"surface": SPEC, "bump": SPEC, "model": [TRANSFORM…], "resolution": 32 | [N_u, N_v],
///                 "displace": false (true displacement: vertices moved to p + d n),
///                 "material": MATERIAL}],
///    "settings": {"width": 256, "height": 256, "clear": [r,g,b(,a)], "ambient": 0.1, "cull_back": true,
///                 "background": "clear" | "environment", "sort_translucent": true,
///                 "target": "rgba8" | "float", "threads": 0 (all)}}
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
///                                    "constant": [r,g,b,a]}, "depth_write": false}
/// ENV: {"type": "lat-long" | "sphere-map", "path": "env.exr"} or
///      {"type": "cube-map", "faces": [+X, −X, +Y, −Y, +Z, −Z paths], "box": {…}, "center": [x,y,z]}
/// TRANSFORM is {"translate": [x,y,z]}, {"rotate_x" | "rotate_y" | "rotate_z": degrees} or
/// {"scale": s | [sx,sy,sz]}; a list multiplies left to right (M = T0 · T1 · …, so the last acts
/// first, as successive glRotate/glTranslate calls). Relative file paths resolve against
/// `folder` (make_scene(read_spec_file("scenes/a.json")) reads them beside the scene file);
/// inline JSON with an empty folder reads them from the working directory. Errors name the
/// JSON path ("scene.objects[1].material.albedo[2]"); a degenerate camera (eye = center, up
/// parallel to the view direction) is a SpecError at "scene.camera.look_at.center" or ".up".
struct Scene {
  World world;  ///< objects, lights, environment: what render() draws
  Mat4 view = Mat4::Identity();
  double fovy = 40, near = 0.5, far = 100;
  RenderSettings settings;
  /// gluPerspective for the settings' aspect ratio.
  Mat4 projection() const;
};
Scene make_scene(std::string_view json, const std::filesystem::path& folder = {});
Scene make_scene(const SpecSource& spec);
/// Renders a scene (render() with its camera).
Image render(const Scene& scene, RenderStats* stats = nullptr);

}  // namespace scene
}  // namespace wrinkle
