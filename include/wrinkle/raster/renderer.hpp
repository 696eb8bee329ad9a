// wrinkle/raster/renderer.hpp — a tiled visibility-buffer renderer that shades with exact bump normals.
//
// 1. Geometry. Every object is tessellated (its (face, u, v) kept per vertex; in displacement
//    mode the vertices move to p + d n), transformed to clip space by projection · view · model,
//    clipped and set up (rasterizer.hpp rules) in fixed chunks of triangles, and binned to
//    64 × 64-pixel tiles.
// 2. Visibility, per tile. The opaque objects' triangles are rasterized in submission order;
//    each pixel keeps the nearest fragment (depth test LESS): its triangle, nothing else. With
//    MSAA (RenderSettings::samples) each sample does, and a pixel gets one fragment per
//    triangle among its samples (adjacent triangles of one smooth piece merged), shaded at the
//    pixel center; the samples are resolved per tile.
// 3. Shading, per tile. Each covered pixel's perspective-correct barycentrics give its
//    (face, u, v), and the surface and its displacement are *evaluated there* (batched per object)
//    — no interpolated normals, so a coarse tessellation shades like the true surface. The
//    normal (by the material's method) goes to eye space with the inverse transpose of
//    view · model. With V = normalize(−P), L = normalize(light − P) (or the light's direction),
//    for each light of color c:
//      lambert      max(n·L, 0) Kd
//      phong        max(n·L, 0) Kd + [n·L > 0] max(R·V, 0)^s Ks,  R = 2 (n·L) n − L
//      blinn-phong  max(n·L, 0) Kd + [n·L > 0] max(n·H, 0)^s Ks,  H = normalize(L + V)
//    each times the light's shadow-map visibility (Light::shadow) and the terminator term
//    (Material::bump_terminator) when set — with Material::specular_aa the lobe is filtered over
//    the normals the pixel's footprint covers — summed with ambient · Kd, clamped to [0, 1], linear
//    (RenderSettings::framebuffer_srgb encodes the stores). Kd is the albedo times the material's
//    texture (image at (s, t) = the face's (u, v) scaled to [0, 1]², or the surface's texture
//    coordinates when its bumps take them (meshes and subdivision surfaces with UVs), through
//    the material's texture transform; trilinear with the pixel's footprint; or a solid texture
//    at the model-space point). A reflective material mixes
//    (1 − k) · that + k · E(r), r = 2 (n·v) n − v with the bumped normal, E the environment (the
//    scene's, the material's own, a cube map captured from the object's center, or — planar
//    mirrors — the scene rendered reflected in the mirror's plane, the two-pass method).
//    Bump mapping keeps the undisplaced position P; in displacement mode P is p + d n.
// 4. Translucency, per tile. Translucent objects (opacity < 1 or a blend state) follow, sorted
//    back to front by the eye-space depth of their bounding-box center (unless sorting is off),
//    each fragment depth-tested against what is drawn, shaded as above with alpha = opacity, and
//    blended (blend.hpp: bit-exact GL 8-bit arithmetic on RGBA8 targets, the formula on float).
//
// Tiles are shaded independently (OpenMP) and every per-pixel result depends only on the
// tile's own fixed work: the image is bit-identical whatever the thread count.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "wrinkle/bump/normals.hpp"
#include "wrinkle/bump/surface_set.hpp"
#include "wrinkle/core/names.hpp"
#include "wrinkle/raster/blend.hpp"
#include "wrinkle/raster/camera.hpp"
#include "wrinkle/raster/environment.hpp"
#include "wrinkle/texture/image.hpp"
#include "wrinkle/texture/sampler.hpp"
#include "wrinkle/texture/solid.hpp"

namespace wrinkle {
inline namespace raster {

enum class ShadingModel { lambert, phong, blinn_phong };
inline constexpr NameTable<ShadingModel, 3> kShadingModelNames{
    "shading model",
    {{{ShadingModel::blinn_phong, "blinn-phong"},
      {ShadingModel::phong, "phong"},
      {ShadingModel::lambert, "lambert"}}}};

/// How a material reflects its surroundings.
enum class Reflection {
  none,
  environment,   ///< the material's environment, or else the scene's
  capture,       ///< a cube map rendered from the object's center (the object itself left out)
  planar_mirror  ///< the two-pass planar mirror (the object must be flat)
};
/// The reflection types of a material (none is the absence of "reflection").
inline constexpr NameTable<Reflection, 3> kReflectionNames{
    "reflection",
    {{{Reflection::environment, "environment"},
      {Reflection::capture, "capture"},
      {Reflection::planar_mirror, "planar-mirror"}}}};

/// Specular anti-aliasing of bumps and normal maps (docs/MATH.md §5.2): what the specular
/// lobe does about the normals spread over a pixel.
enum class SpecularAA {
  none,      ///< the lobe at the pixel center's normal
  toksvig,   ///< Toksvig 2005: s' = f s from the length of the mean normal over the mip footprint
  footprint  ///< the bumped normal's covariance over the pixel's exact footprint, added to the lobe
};
inline constexpr NameTable<SpecularAA, 3> kSpecularAANames{
    "specular anti-aliasing",
    {{{SpecularAA::none, "none"},
      {SpecularAA::toksvig, "toksvig"},
      {SpecularAA::footprint, "footprint"}}}};

struct Material {
  ShadingModel shading = ShadingModel::blinn_phong;
  Vec3 albedo = Vec3(0.8, 0.8, 0.8);  ///< Kd (multiplied by a texture when there is one)
  double specular = 0.0;              ///< Ks
  double shininess = 32.0;
  NormalMethod bump_method = NormalMethod::exact;  ///< exact, first_order, surface_gradient or none
  std::shared_ptr<const Texture> texture;          ///< albedo image at the face's (u, v)
  SamplerOptions sampler{Wrap::repeat, Wrap::repeat, Filter::trilinear};
  /// Applied to the texture's coordinates before the lookup (glTF's KHR_texture_transform).
  TextureTransform texture_transform;
  std::shared_ptr<const SolidField> solid;  ///< albedo: mix(solid_colors) by a solid texture
  Vec3 solid_colors[2] = {Vec3(0.9, 0.9, 0.85), Vec3(0.3, 0.3, 0.35)};
  Reflection reflection = Reflection::none;
  double reflectivity = 1.0;   ///< k, the weight of the reflection (when reflecting)
  double gloss = 0.0;          ///< Phong lobe exponent of glossy reflections; 0: a mirror
  EnvironmentPtr environment;  ///< for Reflection::environment; null: the scene's
  int capture_size = 128;      ///< face size of a captured cube map
  std::optional<BoxProjection> capture_box;  ///< box-project the captured cube map in this room
  /// Clip planes of the capture's six views; 0: derived from the scene (far just beyond the
  /// farthest corner of the other objects' bounding boxes, near = far · 1e-5).
  double capture_near = 0, capture_far = 0;
  double opacity = 1.0;             ///< alpha of the shaded color
  std::optional<BlendState> blend;  ///< translucent objects: default SRC_ALPHA, ONE_MINUS_SRC_ALPHA
  bool depth_write = false;         ///< translucent objects: write depth (opaque ones always do)
  /// The bump-terminator fix of Conty Estevez et al. 2019: each light's contribution times
  /// G' = −G³ + G² + G, G = min(1, (n_g·L) / ((n·L)(n_g·n))), n_g the unbumped normal: the
  /// bumped shading fades out where the surface itself turns away from the light.
  bool bump_terminator = false;
  /// Specular anti-aliasing of the bump (unset: RenderSettings::specular_aa; docs/MATH.md
  /// §5.2). Applies to bumped blinn-phong and phong materials with specular > 0.
  /// toksvig: L = |E[n]| over the isotropic footprint of the mip level GL would pick (a normal
  /// map's own mip level; for other bumps 1 − σ² from their gradient moments there),
  /// s' = f s, f = L / (L + s (1 − L)), the lobe times (1 + f s)/(1 + s).
  /// footprint: the bump gradient's mean and covariance over the pixel's exact footprint in
  /// (u, v) (Displacement::gradient_moments, normal_spread_batch), mapped to the normal's mean
  /// and covariance C with the surface's own curvature, and convolved with the lobe taken as a
  /// Gaussian of width α² = 2/(s + 2): along H's tangential direction d the exponent is
  /// dᵀA⁻¹d − 2, A = I/(s + 2) + C, the peak times (1/(s + 2))/√det A (for C = σ² I:
  /// α'² = α² + 2σ², s' = 2/α'² − 2; phong, whose reflected vector turns twice as fast, takes
  /// α² + 8σ², isotropic). Both scale the diffuse term by the mean normal's length.
  std::optional<SpecularAA> specular_aa;
  /// footprint: the normals' covariance is added times this (1: as derived; the engines'
  /// constants correspond to 0.25 (Unity, 0.5/κ on α²) … 1 (Filament, 2/κ), docs/MATH.md §5.2).
  double specular_aa_variance = 1.0;
  bool translucent() const { return opacity < 1 || blend.has_value(); }
};

struct Light {
  Vec3 position =
      Vec3(0, 0, 1);  ///< eye space; for a directional light, the direction *towards* it
  Vec3 color = Vec3(1, 1, 1);
  bool directional = false;
  /// Shadows from a shadow map of the opaque objects: orthographic over the scene's box for a
  /// directional light, a cube map (six 90° faces) for a point light; shadow_map_size texels a
  /// side; GL's polygon offset as the slope-scaled bias; bilinear PCF (docs/MATH.md §5.1).
  bool shadow = false;
  int shadow_map_size = 2048;
};

struct RenderObject {
  SurfaceSet surface;
  DisplacementPtr bump;  ///< may be null: no bump
  Material material;
  Mat4 model = Mat4::Identity();
  int resolution = 32;    ///< tessellation grid cells per face along u
  int resolution_v = 0;   ///< along v; 0: as along u
  bool displace = false;  ///< true displacement: move the vertices to p + d n (needs a bump)
};

/// What is rendered: objects, lights (eye space) and an optional environment, which
/// reflective materials see and which can fill the background.
struct World {
  std::vector<RenderObject> objects;
  std::vector<Light> lights;
  EnvironmentPtr environment;
};

enum class RenderTarget { rgba8, float32 };
inline constexpr NameTable<RenderTarget, 2> kRenderTargetNames{
    "render target", {{{RenderTarget::rgba8, "rgba8"}, {RenderTarget::float32, "float"}}}};

struct RenderSettings {
  int width = 256, height = 256;
  Vec4 clear = Vec4(0, 0, 0, 1);        ///< glClearColor (RGBA)
  bool background_environment = false;  ///< fill uncovered pixels with the environment instead
  double ambient = 0.1;
  bool cull_back = true;
  bool sort_translucent = true;  ///< back to front; false: in the order given
  RenderTarget target = RenderTarget::rgba8;
  /// GL_FRAMEBUFFER_SRGB on an sRGB RGBA8 target: shading stays linear; every store, the clear
  /// color included, is encoded by GL's formula (srgb_encode8, raster/blend.hpp; alpha stays
  /// linear); blending decodes the destination, blends in linear (the float formula) and
  /// encodes the result. The float target is linear either way.
  bool framebuffer_srgb = false;
  /// Multisampling as GL does it (1, 2, 4 or 8 samples per pixel, at the standard positions,
  /// raster::sample_positions): coverage, the depth test and blending per sample; shading once
  /// per pixel per triangle at the pixel center (its weights extrapolated as GL's attributes
  /// are, the (face, u, v) clamped to the face), adjacent triangles of one smooth piece once;
  /// a box resolve (RGBA8: the mean rounded to nearest; sRGB: the mean of the decoded samples,
  /// encoded; float: in float).
  int samples = 1;
  /// Supersampling, the reference of every anti-aliasing figure: K × K samples per pixel (at
  /// ((i + ½)/K, (j + ½)/K)), each shaded at its own (face, u, v) with textures filtered over
  /// its own 1/K-pixel footprint, each rendered to a float target, averaged in linear (a box),
  /// then stored as the target stores. 1 … 64; K > 1 needs samples = 1.
  int supersample = 1;
  /// Specular anti-aliasing of the materials that do not set their own (Material::specular_aa).
  SpecularAA specular_aa = SpecularAA::none;
  int threads = 0;  ///< 0: thread_count() (WRINKLE_THREADS, else all hardware threads)
  /// Called once per tile with the fraction of tiles done, one call at a time: the fractions
  /// increase strictly and the last is exactly 1.0. A slow callback holds up the other threads.
  std::function<void(double)> progress;
};

/// Time spent in each stage of the last render(), in milliseconds: tessellation and vertex
/// transforms; triangle setup and binning; rasterization and shading of the tiles; the extra
/// passes of captured cube maps and planar mirrors; the shadow maps.
struct RenderStats {
  double tessellate_ms = 0, geometry_ms = 0, raster_shade_ms = 0, passes_ms = 0, shadows_ms = 0;
  long long triangles = 0, fragments_shaded = 0;
};

/// Working memory kept from one render to the next (frames of an animation, benchmarks): the
/// tessellations, triangle setups, bins and framebuffer of a render are reused by the next,
/// so the system need not hand out and zero fresh pages every frame (measured: that costs the
/// benchmark scene more than a third of its single-thread frame time). One per thread that renders.
class RenderCache {
 public:
  RenderCache();
  ~RenderCache();
  RenderCache(RenderCache&&) noexcept;
  RenderCache& operator=(RenderCache&&) noexcept;
  struct Impl;  ///< opaque: the renderer's buffers
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Renders RGBA into a new image (row 0 at the bottom): the clear color where no object is.
/// On an RGBA8 target every value is k/255 exactly. Throws ArgumentError for a bad
/// size, a displacement object without a bump, or a planar mirror that is not flat.
Image render(const World& world, const Mat4& view, const Mat4& projection,
             const RenderSettings& settings, RenderStats* stats = nullptr,
             RenderCache* cache = nullptr);

/// The bytes of an RGBA8 render: 4 per pixel, row 0 at the bottom.
struct Rgba8Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> data;
};
/// render() onto an RGBA8 target (settings.target is ignored), without the conversion to an
/// Image of floats: what a GL framebuffer read back would hold.
Rgba8Image render_rgba8(const World& world, const Mat4& view, const Mat4& projection,
                        RenderSettings settings, RenderStats* stats = nullptr,
                        RenderCache* cache = nullptr);
/// The same into `out`, reusing its memory and the cache's: the steady state of an animation
/// allocates nothing.
void render_rgba8(const World& world, const Mat4& view, const Mat4& projection,
                  RenderSettings settings, Rgba8Image& out, RenderCache& cache,
                  RenderStats* stats = nullptr);

/// The same with the objects and lights given separately (no environment).
Image render(const std::vector<RenderObject>& objects, const Mat4& view, const Mat4& projection,
             const std::vector<Light>& lights, const RenderSettings& settings);

/// A cube map of the world seen from `center` (world space): six square renders with 90°
/// views, one per face in the GL orientation (cube_direction: the camera's right is +s, its
/// up +t), near/far as given, or when 0 derived from the scene (capture_clip_range). Object
/// `exclude` (an index, or −1) is left out — the object that will reflect it. The world's lights are in the eye space of `view`, the main camera; where no
/// object is, the faces show the world's environment (if any), else the clear color.
CubeMap capture_cube_map(const World& world, const Mat4& view, const Vec3& center, int size,
                         const RenderSettings& settings, int exclude = -1, double near = 0,
                         double far = 0);

/// Clip planes that see every world-space box in `boxes` (min, max corners) from `center`: far
/// 1 % beyond the farthest box corner, near = far · 1e-5 (depth is kept in double precision, so
/// the ratio costs no visible precision). With no boxes, (1e-5, 1).
std::pair<double, double> capture_clip_range(const Vec3& center,
                                             const std::vector<std::pair<Vec3, Vec3>>& boxes);

}  // namespace raster
}  // namespace wrinkle
