#include "wrinkle/texture/tangents.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include "wrinkle/core/error.hpp"
#include "wrinkle/core/math.hpp"

namespace wrinkle::texture {

std::vector<Eigen::Vector4d> mikktspace_tangents(const TriangleMesh& m) {
  if (m.normals.size() != m.positions.size() || m.uvs.size() != m.positions.size())
    throw ArgumentError("mikktspace_tangents: the mesh needs one normal and one UV per vertex");
  const std::size_t nt = m.triangles.size();
  struct CornerFrame {
    Vec3 t, b;
    double weight;
    bool orient;
    bool valid;
  };
  std::vector<CornerFrame> corners(3 * nt);
  for (std::size_t f = 0; f < nt; ++f) {
    const auto& tri = m.triangles[f];
    const Vec3 p0 = m.positions[static_cast<std::size_t>(tri[0])];
    const Vec2 w0 = m.uvs[static_cast<std::size_t>(tri[0])];
    const Vec3 dp1 = m.positions[static_cast<std::size_t>(tri[1])] - p0,
               dp2 = m.positions[static_cast<std::size_t>(tri[2])] - p0;
    const Vec2 d1 = m.uvs[static_cast<std::size_t>(tri[1])] - w0,
               d2 = m.uvs[static_cast<std::size_t>(tri[2])] - w0;
    const double det = d1.x() * d2.y() - d2.x() * d1.y();
    // ∂p/∂u and ∂p/∂v of the triangle, up to the positive factor 1/|det| (as MikkTSpace scales
    // them by the orientation sign, not by 1/det).
    const double sign = det > 0 ? 1.0 : -1.0;
    const Vec3 T = sign * (dp1 * d2.y() - dp2 * d1.y()), B = sign * (dp2 * d1.x() - dp1 * d2.x());
    const bool orient = det > 0;
    for (int c = 0; c < 3; ++c) {
      const std::size_t vi = static_cast<std::size_t>(tri[c]);
      const Vec3 n = m.normals[vi].normalized();
      const Vec3 e1 = m.positions[static_cast<std::size_t>(tri[(c + 1) % 3])] - m.positions[vi];
      const Vec3 e2 = m.positions[static_cast<std::size_t>(tri[(c + 2) % 3])] - m.positions[vi];
      const Vec3 a = e1 - n * n.dot(e1), b = e2 - n * n.dot(e2);
      CornerFrame& k = corners[3 * f + static_cast<std::size_t>(c)];
      k.orient = orient;
      Vec3 t = T - n * n.dot(T), bt = B - n * n.dot(B);
      k.valid = det != 0 && t.squaredNorm() > 0 && a.squaredNorm() > 0 && b.squaredNorm() > 0;
      if (!k.valid) continue;
      k.t = t.normalized();
      k.b = bt.squaredNorm() > 0 ? Vec3(bt.normalized()) : Vec3::Zero();
      k.weight = angle_between(a, b);
    }
  }
  // Weld: corners of one vertex with one orientation share a frame.
  std::map<std::pair<int, bool>, std::pair<Vec3, Vec3>> groups;
  for (std::size_t f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) {
      const CornerFrame& k = corners[3 * f + static_cast<std::size_t>(c)];
      auto& g = groups
                    .try_emplace({m.triangles[f][static_cast<std::size_t>(c)], k.orient},
                                 Vec3::Zero(), Vec3::Zero())
                    .first->second;  // Eigen vectors do not zero themselves
      if (k.valid) g.first += k.weight * k.t, g.second += k.weight * k.b;
    }
  std::vector<Eigen::Vector4d> out(3 * nt);
  for (std::size_t f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) {
      const int vi = m.triangles[f][static_cast<std::size_t>(c)];
      const CornerFrame& k = corners[3 * f + static_cast<std::size_t>(c)];
      const Vec3 n = m.normals[static_cast<std::size_t>(vi)].normalized();
      Vec3 t = groups.at({vi, k.orient}).first;
      t -= n * n.dot(t);
      const double sign = k.orient ? 1.0 : -1.0;
      t = t.squaredNorm() > 0 ? Vec3(t.normalized()) : n.unitOrthogonal();
      out[3 * f + static_cast<std::size_t>(c)] = Eigen::Vector4d(t.x(), t.y(), t.z(), sign);
    }
  return out;
}

}  // namespace wrinkle::texture
