// wrinkle/raster/environment.hpp — environment maps: cube maps, sphere maps, lat-long maps.
//
// Conventions (docs/MATH.md §5):
// - Cube maps follow the OpenGL specification (4.6 §8.13, table 8.19): the face is the major
//   axis of r (ties go to x, then y, then z), and with (sc, tc, ma) from the table
//       +X: (−rz, −ry, rx)   −X: (+rz, −ry, rx)   +Y: (+rx, +rz, ry)
//       −Y: (+rx, −rz, ry)   +Z: (+rx, −ry, rz)   −Z: (−rx, −ry, rz)
//   s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2. Faces are ordered +X, −X, +Y, −Y, +Z, −Z; each is
//   a square Image with t = 0 in row 0 (as every wrinkle image). Filtering is *seamless*
//   bilinear (GL_TEXTURE_CUBE_MAP_SEAMLESS): a texel beyond a face's edge is the texel of the
//   neighboring face that contains its center's direction; beyond a corner (two of the four
//   texels off the face in both s and t) it is the mean of the three texels that meet there,
//   as the specification recommends.
// - Sphere maps are GL_SPHERE_MAP: m = 2 sqrt(rx² + ry² + (rz + 1)²), (s, t) = (rx/m + ½, ry/m + ½)
//   with r in *eye* space; bilinear, clamp to edge.
// - Lat-long maps: (s, t) = (atan2(ry, rx)/(2π) mod 1, acos(−rz)/π) with r in world space (z up);
//   bilinear, repeat in s, clamp in t. A unit sphere textured with the image shows at (u, v)
//   the color seen in the direction n(u, v).
// - A cube map can be box-projected (parallax-corrected): with the box [lo, hi] of the room it
//   was captured in and the capture point c, the lookup for a reflection r from point P
//   uses the direction h − c, h = P + t r the point where the ray leaves the box — so an
//   off-center object sees what a ray from *it* would hit, not what a ray from c would.
#pragma once

#include <array>
#include <memory>
#include <optional>

#include "wrinkle/texture/image.hpp"
#include "wrinkle/texture/sampler.hpp"

namespace wrinkle {
inline namespace raster {

/// What an environment lookup needs: the direction in world and in eye space, and the
/// world-space point that reflects (for box projection).
struct EnvironmentQuery {
  Vec3 world_direction;
  Vec3 eye_direction;
  Vec3 world_point = Vec3::Zero();
  Eigen::Matrix3d world_to_eye = Eigen::Matrix3d::Identity();  ///< for lobes (glossy_lookup)
};

class Environment {
 public:
  virtual ~Environment() = default;
  /// RGBA seen in the query's direction.
  virtual Eigen::Vector4d lookup(const EnvironmentQuery& q) const = 0;
};
using EnvironmentPtr = std::shared_ptr<const Environment>;

/// Face index and (s, t) of a cube-map direction; a zero or non-finite one gives (s, t) = (0.5, 0.5).
struct CubeCoord {
  int face;
  double s, t;
};
CubeCoord cube_face(const Vec3& r);
/// The (unnormalized) direction of (s, t) on `face`: the inverse of cube_face on the unit cube.
Vec3 cube_direction(int face, double s, double t);

struct BoxProjection {
  Vec3 lo, hi;  ///< the room's box (world space)
  Vec3 center;  ///< where the cube map was captured (inside the box)
};

class CubeMap final : public Environment {
 public:
  /// Six square faces of one size, ordered +X, −X, +Y, −Y, +Z, −Z; ImageError otherwise.
  explicit CubeMap(std::array<Image, 6> faces, std::optional<BoxProjection> box = std::nullopt);
  const Image& face(int f) const { return faces_[static_cast<std::size_t>(f)]; }
  int size() const { return faces_[0].width(); }
  /// Seamless bilinear sample in direction r.
  Eigen::Vector4d sample(const Vec3& r) const;
  /// The lookup direction for a reflection r from point p: r itself, or box-projected.
  Vec3 lookup_direction(const Vec3& p, const Vec3& r) const;
  Eigen::Vector4d lookup(const EnvironmentQuery& q) const override;
  const std::optional<BoxProjection>& box() const { return box_; }
  /// The faces unfolded into the conventional 4N × 3N cross of GL cube maps: −X, +Z, +X, −Z
  /// across the middle, +Y above +Z, −Y below it, each face with s to the right and t
  /// downward, so that neighboring faces meet edge to edge (for display; the rest is clear).
  Image unfolded() const;

 private:
  Eigen::Vector4d texel(int face, int i, int j) const;  // i, j may be one step outside the face
  std::array<Image, 6> faces_;
  std::optional<BoxProjection> box_;
};

/// (s, t) of GL_SPHERE_MAP for an eye-space reflection vector.
Vec2 sphere_map_st(const Vec3& r_eye);
class SphereMap final : public Environment {
 public:
  explicit SphereMap(Image image);
  Eigen::Vector4d lookup(const EnvironmentQuery& q) const override;
  const Texture& texture() const { return texture_; }

 private:
  Texture texture_;
};

/// (s, t) of a lat-long map for a world-space direction.
Vec2 lat_long_st(const Vec3& r_world);
class LatLongMap final : public Environment {
 public:
  explicit LatLongMap(Image image);
  Eigen::Vector4d lookup(const EnvironmentQuery& q) const override;
  const Texture& texture() const { return texture_; }

 private:
  Texture texture_;
};

/// Mean of the environment over a Phong lobe cos^g around r (g = gloss exponent > 0), by a
/// fixed set of `samples` directions (a Fibonacci spiral in the lobe's cumulative distribution):
/// deterministic, so renders are reproducible. g = 0 is the mirror direction alone.
Eigen::Vector4d glossy_lookup(const Environment& env, const EnvironmentQuery& q, double gloss,
                              int samples = 32);

/// The direction of (s, t) on a lat-long map (the inverse of lat_long_st).
Vec3 lat_long_direction(double s, double t);

}  // namespace raster
}  // namespace wrinkle
