// wrinkle/texture/normal_map.hpp — tangent-space normal maps: baking and decoding (docs/MATH.md §4).
//
// Frame at (u, v): T = normalize(p_u), B = n × T, n (right-handed; OpenGL/glTF convention,
// +X right, +Y up; DirectX flips green). A normal n' is stored as (n'·T, n'·B, n'·n) encoded
// rgb = ½ m + ½, quantized to 8 or 16 bits; a flat map is (0.5, 0.5, 1) — (128, 128, 255).
//
// Baking: texel (i, j) of a W × H map is the point (u, v) = (u0 + (i + ½)/W · (u1 − u0),
// v0 + (j + ½)/H · (v1 − v0)) of a one-face surface over [u0, u1] × [v0, v1]; its normal is the
// displaced normal by `method`. Decoding looks the map up at the same domain-normalized
// coordinates, as height maps and albedo textures do: one texture convention everywhere.
//
// Decoding as a bump: a normal map has no height, but it defines the surface gradient: a
// tangent-space normal (a, b, c) equals normalize(n − g) for g = −(a T + b B)/c, so the map acts
// as a displacement with d = 0, d_u = g·p_u, d_v = g·p_v — exact and first-order normals then
// both reproduce the map's normal exactly. Lookups are bilinear at texel centers (OpenGL), the
// decoded vector renormalized. It depends on the surface's frame: bound per face, as solid bumps.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/bump/normals.hpp"
#include "wrinkle/core/names.hpp"
#include "wrinkle/texture/image.hpp"
#include "wrinkle/texture/sampler.hpp"

namespace wrinkle {
inline namespace texture {

enum class NormalMapConvention { opengl, directx };
inline constexpr NameTable<NormalMapConvention, 2> kNormalMapConventionNames{
    "normal-map convention",
    {{{NormalMapConvention::opengl, "opengl"}, {NormalMapConvention::directx, "directx"}}}};

struct BakeOptions {
  int width = 256, height = 256;
  NormalMethod method = NormalMethod::first_order;
  NormalMapConvention convention = NormalMapConvention::opengl;
  int threads = 0;  ///< 0: thread_count() (set_default_threads, WRINKLE_THREADS, all cores)
};

/// The tangent frame (T, B, n) at a sample (T = normalize(p_u), B = n × T).
struct TangentFrame {
  Vec3 T, B, n;
};
TangentFrame tangent_frame(const SurfaceSample& s, const Vec3& n);

/// Bakes the tangent-space normal map (3 channels, values in [0, 1], not yet quantized).
Image bake_normal_map(const Surface& surface, const DisplacementPtr& bump,
                      const BakeOptions& options);

/// Decodes texel-space rgb into a unit tangent-space normal (flipping green for DirectX).
Vec3 decode_normal(const Eigen::Vector4d& rgb, NormalMapConvention convention);

/// How a normal map is looked up beyond its convention (glTF's normalTexture): the sampler's
/// wraps and filter (trilinear is bilinear here: a bump has no pixel footprint), a transform of
/// the texture coordinates, and glTF's scale, which multiplies the decoded x and y before the
/// normal is renormalized.
struct NormalMapLookup {
  SamplerOptions sampler{Wrap::repeat, Wrap::repeat, Filter::bilinear};
  TextureTransform transform;
  double scale = 1;
};

class NormalMapDisplacement final : public Displacement {
 public:
  NormalMapDisplacement(Image map, NormalMapConvention convention, Wrap wrap, SurfacePtr surface);
  /// A map shared by several objects (a glTF texture used by several primitives).
  NormalMapDisplacement(std::shared_ptr<const Texture> map, NormalMapConvention convention,
                        const NormalMapLookup& lookup, SurfacePtr surface);
  BumpSample eval(double u, double v) const override;
  std::string type() const override { return "normal_map"; }
  DisplacementPtr bound_to(const SurfacePtr& surface) const override;
  /// Meshes with normals, UVs and corner tangents are evaluated in chunks of any faces, each
  /// point as the map bound to its face would evaluate it (bit-identical), without binding.
  bool evaluates_on(const PackedMesh& mesh) const override;
  void eval_mesh_chunk(const MeshChunk& chunk, BumpChunk& out) const override;
  /// From the map's mip levels (LEAN mapping, Olano and Baker 2010): the slopes
  /// (−m_x/m_z, −m_y/m_z) of the decoded normals, their squares and products, and the normals
  /// themselves, mipmapped once and looked up over the footprint with anisotropic taps along
  /// its long axis; then mapped to (d_u, d_v) in the frame as eval() does. Also gives
  /// normal_length (Toksvig's |E[n']|). Meshes with corner tangents take the default.
  GradientMoments gradient_moments(double u, double v, const Footprint& fp) const override;

 private:
  struct Moments;  // the mipmapped slope moments, built on first use and shared by bound copies
  const Moments& moments() const;
  Vec3 decoded(const Vec2& st) const;
  // The (d_u, d_v) whose first-order normal is the map normal m decoded in the frame ts.
  static BumpSample in_frame(const Vec3& m, const TangentSpace& ts, const Vec3& n, const Vec3& p_u,
                             const Vec3& p_v);
  std::shared_ptr<const Texture> map_;
  NormalMapConvention convention_;
  NormalMapLookup lookup_;
  SurfacePtr surface_;
  std::shared_ptr<Moments> moments_;
  std::shared_ptr<std::once_flag> moments_once_;
};

}  // namespace texture
}  // namespace wrinkle
