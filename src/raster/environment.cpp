// Environment maps (conventions in include/wrinkle/raster/environment.hpp).
#include "wrinkle/raster/environment.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "wrinkle/core/error.hpp"
#include "wrinkle/core/math.hpp"

namespace wrinkle::raster {

CubeCoord cube_face(const Vec3& r) {
  const double ax = std::abs(r.x()), ay = std::abs(r.y()), az = std::abs(r.z());
  double sc, tc, ma;
  int face;
  if (ax >= ay && ax >= az) {
    face = r.x() >= 0 ? 0 : 1, ma = ax;
    sc = r.x() >= 0 ? -r.z() : r.z(), tc = -r.y();
  } else if (ay >= az) {
    face = r.y() >= 0 ? 2 : 3, ma = ay;
    sc = r.x(), tc = r.y() >= 0 ? r.z() : -r.z();
  } else {
    face = r.z() >= 0 ? 4 : 5, ma = az;
    sc = r.z() >= 0 ? r.x() : -r.x(), tc = -r.y();
  }
  const double s = 0.5 * (sc / ma + 1), t = 0.5 * (tc / ma + 1);
  // A zero or non-finite direction has no face: the center of the one chosen (never NaN,
  // which would reach a float-to-int conversion in the lookups).
  if (!(std::isfinite(s) && std::isfinite(t))) return {face, 0.5, 0.5};
  return {face, s, t};
}

Vec3 cube_direction(int face, double s, double t) {
  const double sc = 2 * s - 1, tc = 2 * t - 1;
  switch (face) {
    case 0:
      return {1, -tc, -sc};
    case 1:
      return {-1, -tc, sc};
    case 2:
      return {sc, 1, tc};
    case 3:
      return {sc, -1, -tc};
    case 4:
      return {sc, -tc, 1};
    case 5:
      return {-sc, -tc, -1};
    default:
      throw ArgumentError("cube_direction: face must be 0 … 5, got " + std::to_string(face));
  }
}

CubeMap::CubeMap(std::array<Image, 6> faces, std::optional<BoxProjection> box)
    : faces_(std::move(faces)), box_(box) {
  const int n = faces_[0].width();
  for (int f = 0; f < 6; ++f) {
    const Image& im = faces_[static_cast<std::size_t>(f)];
    if (im.empty() || im.width() != n || im.height() != n)
      throw ImageError("cube map: face " + std::to_string(f) +
                       " must be square and of the size of face 0 (" + std::to_string(n) + " x " +
                       std::to_string(n) + "), got " + std::to_string(im.width()) + " x " +
                       std::to_string(im.height()));
  }
  if (box_) {
    const BoxProjection& b = *box_;
    if (!b.lo.allFinite() || !b.hi.allFinite() || !b.center.allFinite() ||
        !(b.lo.array() < b.hi.array()).all())
      throw ArgumentError("cube map: the projection box needs finite lo < hi");
    if (!(b.center.array() > b.lo.array()).all() || !(b.center.array() < b.hi.array()).all())
      throw ArgumentError("cube map: the capture center must lie inside the projection box");
  }
}

Eigen::Vector4d CubeMap::texel(int face, int i, int j) const {
  const int n = size();
  const bool in_i = i >= 0 && i < n, in_j = j >= 0 && j < n;
  if (in_i && in_j) return faces_[static_cast<std::size_t>(face)].texel(i, j);
  if (!in_i && !in_j) {  // beyond a corner: the mean of the three texels that meet there
    const int ci = std::clamp(i, 0, n - 1), cj = std::clamp(j, 0, n - 1);
    return (texel(face, ci, cj) + texel(face, i, cj) + texel(face, ci, j)) / 3.0;
  }
  // One step beyond an edge: the texel of the neighboring face holding this texel center's direction.
  const CubeCoord c = cube_face(cube_direction(face, (i + 0.5) / n, (j + 0.5) / n));
  const int ni = std::clamp(static_cast<int>(std::floor(c.s * n)), 0, n - 1);
  const int nj = std::clamp(static_cast<int>(std::floor(c.t * n)), 0, n - 1);
  return faces_[static_cast<std::size_t>(c.face)].texel(ni, nj);
}

Eigen::Vector4d CubeMap::sample(const Vec3& r) const {
  const CubeCoord c = cube_face(r);
  const int n = size();
  const double x = c.s * n - 0.5, y = c.t * n - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double a = x - fx, b = y - fy;
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  return (1 - a) * (1 - b) * texel(c.face, i, j) + a * (1 - b) * texel(c.face, i + 1, j) +
         (1 - a) * b * texel(c.face, i, j + 1) + a * b * texel(c.face, i + 1, j + 1);
}

Vec3 CubeMap::lookup_direction(const Vec3& p, const Vec3& r) const {
  if (!box_) return r;
  // The exit point of the ray p + t r from the box (slab method; p is assumed inside).
  double t_exit = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (r[k] > 0) t_exit = std::min(t_exit, (box_->hi[k] - p[k]) / r[k]);
    if (r[k] < 0) t_exit = std::min(t_exit, (box_->lo[k] - p[k]) / r[k]);
  }
  if (!(t_exit > 0) || !std::isfinite(t_exit)) return r;  // outside the box: no correction
  return p + t_exit * r - box_->center;
}

Eigen::Vector4d CubeMap::lookup(const EnvironmentQuery& q) const {
  return sample(lookup_direction(q.world_point, q.world_direction));
}

Image CubeMap::unfolded() const {
  const int n = size();
  Image out(4 * n, 3 * n, 4);
  // (face, column, row from the top) of the cross.
  const int place[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector4d c = faces_[static_cast<std::size_t>(f)].texel(i, j);
        // t downward: texel row j is display row (row-from-top · n + j), i.e. image row from the bottom:
        const int y = 3 * n - 1 - (place[f][1] * n + j);
        for (int k = 0; k < 4; ++k) out.at(place[f][0] * n + i, y, k) = static_cast<float>(c[k]);
      }
  return out;
}

Vec2 sphere_map_st(const Vec3& r) {
  const double m = 2 * std::sqrt(r.x() * r.x() + r.y() * r.y() + (r.z() + 1) * (r.z() + 1));
  if (!(m > 0))
    return {0.5, 0.5};  // r = (0, 0, −1): the map's rim, any point of it; take the center's ray
  return {r.x() / m + 0.5, r.y() / m + 0.5};
}

SphereMap::SphereMap(Image image) : texture_(image) {}

Eigen::Vector4d SphereMap::lookup(const EnvironmentQuery& q) const {
  const Vec2 st = sphere_map_st(q.eye_direction.normalized());
  return texture_.sample(st.x(), st.y(),
                         {Wrap::clamp_to_edge, Wrap::clamp_to_edge, Filter::bilinear});
}

Vec2 lat_long_st(const Vec3& r) {
  const Vec3 d = r.normalized();
  double s = std::atan2(d.y(), d.x()) / kTwoPi;
  if (s < 0) s += 1;
  if (s >= 1) s = 0;
  return {s, std::acos(std::clamp(-d.z(), -1.0, 1.0)) / kPi};
}

Vec3 lat_long_direction(double s, double t) {
  const double phi = kTwoPi * s, theta = kPi * t;
  return {std::cos(phi) * std::sin(theta), std::sin(phi) * std::sin(theta), -std::cos(theta)};
}

LatLongMap::LatLongMap(Image image) : texture_(image) {}

Eigen::Vector4d LatLongMap::lookup(const EnvironmentQuery& q) const {
  const Vec2 st = lat_long_st(q.world_direction);
  return texture_.sample(st.x(), st.y(), {Wrap::repeat, Wrap::clamp_to_edge, Filter::bilinear});
}

Eigen::Vector4d glossy_lookup(const Environment& env, const EnvironmentQuery& q, double gloss,
                              int samples) {
  if (!(gloss > 0) || samples < 2) return env.lookup(q);
  const Vec3 r = q.world_direction.normalized();
  // An orthonormal frame around r (Duff et al.'s branchless construction).
  const double sign = std::copysign(1.0, r.z());
  const double a = -1.0 / (sign + r.z()), b = r.x() * r.y() * a;
  const Vec3 t1(1 + sign * r.x() * r.x() * a, sign * b, -sign * r.x());
  const Vec3 t2(b, sign + r.y() * r.y() * a, -r.y());
  constexpr double kGolden = 0.6180339887498949;
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  EnvironmentQuery s = q;
  for (int k = 0; k < samples; ++k) {
    // cos θ distributed as cos^g: F(cos θ) = cos^(g+1) θ.
    const double cos_t = std::pow((k + 0.5) / samples, 1.0 / (gloss + 1));
    const double sin_t = safe_sqrt(1 - cos_t * cos_t);
    const double phi = kTwoPi * (k * kGolden - std::floor(k * kGolden));
    s.world_direction = cos_t * r + sin_t * (std::cos(phi) * t1 + std::sin(phi) * t2);
    s.eye_direction = q.world_to_eye * s.world_direction;
    sum += env.lookup(s);
  }
  return sum / samples;
}

}  // namespace wrinkle::raster
