// wrinkle/raster/renderer.hpp — a visibility-buffer renderer that shades with exact bump normals.
//
// Pass 1 (visibility): every object is tessellated (the parameter (face, u, v) kept per vertex),
// transformed to clip space by projection · view · model and rasterized (rasterizer.hpp); each
// pixel keeps the nearest fragment (depth test LESS): object, triangle, barycentrics.
// Pass 2 (shading): each covered pixel's (face, u, v) is interpolated from its triangle and the
// surface and its displacement are *evaluated there* — no interpolated normals, so a coarse
// tessellation shades like the true surface. The normal (by the material's method) goes to eye
// space with the inverse transpose of view · model, then Blinn-Phong:
//   V = normalize(−P), L = normalize(light − P) (or the light's direction), H = normalize(L + V)
//   colour = ambient Kd + Σ_lights c_l (max(n·L, 0) Kd + [n·L > 0] max(n·H, 0)^shininess Ks)
// clamped to [0, 1], no gamma. The positions stay those of the undisplaced surface (bump
// mapping); the bump only changes normals.
#pragma once

#include <vector>

#include "wrinkle/bump/normals.hpp"
#include "wrinkle/raster/camera.hpp"
#include "wrinkle/scene/surface_set.hpp"
#include "wrinkle/texture/image.hpp"

namespace wrinkle {

struct Material {
  Vec3 albedo = Vec3(0.8, 0.8, 0.8);  ///< Kd
  double specular = 0.0;              ///< Ks
  double shininess = 32.0;
  NormalMethod bump_method = NormalMethod::exact;  ///< exact, first_order, surface_gradient or none
};

struct Light {
  Vec3 position = Vec3(0, 0, 1);  ///< eye space; for a directional light, the direction *towards* it
  Vec3 colour = Vec3(1, 1, 1);
  bool directional = false;
};

struct RenderObject {
  SurfaceSet surface;
  DisplacementPtr bump;  ///< may be null: no bump
  Material material;
  Mat4 model = Mat4::Identity();
  int resolution = 32;    ///< tessellation grid cells per face along u
  int resolution_v = 0;  ///< along v; 0: as along u
};

struct RenderSettings {
  int width = 256, height = 256;
  Vec4 clear = Vec4(0, 0, 0, 1);  ///< glClearColor (RGBA)
  double ambient = 0.1;
  bool cull_back = true;
};

/// Renders RGBA into a new image (row 0 at the bottom): the clear colour where no object is,
/// alpha 1 where one is.
Image render(const std::vector<RenderObject>& objects, const Mat4& view, const Mat4& projection,
             const std::vector<Light>& lights, const RenderSettings& settings);

}  // namespace wrinkle
