#include "wrinkle/texture/tangents.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

#include "wrinkle/core/error.hpp"
#include "wrinkle/core/math.hpp"

namespace wrinkle::texture {

std::vector<Eigen::Vector4d> mikktspace_tangents(const TriangleMesh& m) {
  if (m.normals.size() != m.positions.size() || m.uvs.size() != m.positions.size())
    throw ArgumentError("mikktspace_tangents: the mesh needs one normal and one UV per vertex");
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    if (!m.positions[v].allFinite() || !m.normals[v].allFinite() || !m.uvs[v].allFinite())
      throw ArgumentError("mikktspace_tangents: vertex " + std::to_string(v) +
                          " has a non-finite position, normal or UV");
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (const int v : m.triangles[f])
      if (v < 0 || static_cast<std::size_t>(v) >= m.positions.size())
        throw IndexError("mikktspace_tangents: triangle " + std::to_string(f) + " names vertex " +
                         std::to_string(v) + " of " + std::to_string(m.positions.size()));
  const std::size_t nt = m.triangles.size();
  struct CornerFrame {
    Vec3 t;
    double weight;
    bool valid;
  };
  std::vector<CornerFrame> corners(3 * nt);
  std::vector<char> tri_orient(nt), zero_area(nt);  // per triangle: det > 0, det = 0
  for (std::size_t f = 0; f < nt; ++f) {
    const auto& tri = m.triangles[f];
    const Vec3 p0 = m.positions[static_cast<std::size_t>(tri[0])];
    const Vec2 w0 = m.uvs[static_cast<std::size_t>(tri[0])];
    const Vec3 dp1 = m.positions[static_cast<std::size_t>(tri[1])] - p0,
               dp2 = m.positions[static_cast<std::size_t>(tri[2])] - p0;
    const Vec2 d1 = m.uvs[static_cast<std::size_t>(tri[1])] - w0,
               d2 = m.uvs[static_cast<std::size_t>(tri[2])] - w0;
    const double det = d1.x() * d2.y() - d2.x() * d1.y();
    // ∂p/∂u of the triangle, up to the positive factor 1/|det| (as MikkTSpace scales it by
    // the orientation sign, not by 1/det). Its bitangent is not needed: B = w (n × T).
    const double sign = det > 0 ? 1.0 : -1.0;
    const Vec3 T = sign * (dp1 * d2.y() - dp2 * d1.y());
    tri_orient[f] = det > 0, zero_area[f] = det == 0;
    for (int c = 0; c < 3; ++c) {
      const std::size_t vi = static_cast<std::size_t>(tri[c]);
      const Vec3 n = m.normals[vi].normalized();
      const Vec3 e1 = m.positions[static_cast<std::size_t>(tri[(c + 1) % 3])] - m.positions[vi];
      const Vec3 e2 = m.positions[static_cast<std::size_t>(tri[(c + 2) % 3])] - m.positions[vi];
      const Vec3 a = e1 - n * n.dot(e1), b = e2 - n * n.dot(e2);
      CornerFrame& k = corners[3 * f + static_cast<std::size_t>(c)];
      const Vec3 t = T - n * n.dot(T);
      k.valid = det != 0 && t.squaredNorm() > 0 && a.squaredNorm() > 0 && b.squaredNorm() > 0;
      if (!k.valid) continue;
      k.t = t.normalized();
      k.weight = angle_between(a, b);
    }
  }
  // Weld by value, as the reference does: vertices whose position, normal and UV are equal
  // are one vertex (a mesh given corner by corner still has its shared vertices).
  const std::size_t nv = m.positions.size();
  const auto key = [&](std::size_t v) {
    const Vec3& p = m.positions[v];
    const Vec3& n = m.normals[v];
    const Vec2& w = m.uvs[v];
    return std::array<double, 8>{p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), w.x(), w.y()};
  };
  std::vector<int> order(nv), weld(nv);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return key(static_cast<std::size_t>(a)) < key(static_cast<std::size_t>(b));
  });
  for (std::size_t i = 0; i < nv; ++i) {
    const std::size_t v = static_cast<std::size_t>(order[i]);
    weld[v] = i > 0 && key(static_cast<std::size_t>(order[i - 1])) == key(v)
                  ? weld[static_cast<std::size_t>(order[i - 1])]
                  : static_cast<int>(v);
  }
  const auto W = [&](std::size_t f, int c) {
    return weld[static_cast<std::size_t>(m.triangles[f][static_cast<std::size_t>(c)])];
  };
  // Neighbors across edges: edge c of triangle f runs from corner c to corner c + 1; the
  // triangle with the same edge the other way round is its neighbor (the first such).
  std::map<std::pair<int, int>, std::size_t> edge_owner;
  for (std::size_t f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) edge_owner.try_emplace({W(f, c), W(f, (c + 1) % 3)}, f);
  std::vector<long long> neighbor(3 * nt, -1);
  for (std::size_t f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) {
      const auto it = edge_owner.find({W(f, (c + 1) % 3), W(f, c)});
      if (it != edge_owner.end() && it->second != f)
        neighbor[3 * f + static_cast<std::size_t>(c)] = static_cast<long long>(it->second);
    }
  // Groups: the corners of one vertex reachable from each other across shared edges through
  // triangles of one orientation share a frame. Corners of a vertex that no edge connects (a
  // bow tie, 4-way mirrored islands meeting at a point) and mirrored islands keep their own.
  // A triangle of zero UV area has no orientation of its own and starts no group: the first
  // group that reaches it takes it in (its orientation becomes the group's, which the groups
  // at its other corners must then match); it contributes nothing to the sums. Its corners no
  // group reaches keep the reference's default frame, T = (1, 0, 0) and w = −1. Groups start
  // from corners in triangle order, as the reference's do.
  std::vector<int> group(3 * nt, -1);
  const auto untouched = [&](std::size_t h) {
    return group[3 * h] < 0 && group[3 * h + 1] < 0 && group[3 * h + 2] < 0;
  };
  std::vector<Vec3> sums;  // per group: the weighted tangents
  std::vector<char> group_orient;
  for (std::size_t f0 = 0; f0 < nt; ++f0)
    for (int c0 = 0; c0 < 3; ++c0) {
      if (group[3 * f0 + static_cast<std::size_t>(c0)] >= 0 || zero_area[f0]) continue;
      const int id = static_cast<int>(sums.size());
      sums.push_back(Vec3::Zero());
      group_orient.push_back(tri_orient[f0]);
      const int v = W(f0, c0);
      const bool orient = tri_orient[f0] != 0;
      group[3 * f0 + static_cast<std::size_t>(c0)] = id;
      std::vector<std::pair<std::size_t, int>> stack = {{f0, c0}};
      while (!stack.empty()) {
        const auto [f, c] = stack.back();
        stack.pop_back();
        for (const int e : {c, (c + 2) % 3}) {  // the two edges of f at v
          const long long g = neighbor[3 * f + static_cast<std::size_t>(e)];
          if (g < 0) continue;
          const std::size_t h = static_cast<std::size_t>(g);
          int k = 0;
          while (k < 3 && W(h, k) != v) ++k;
          if (k == 3 || group[3 * h + static_cast<std::size_t>(k)] >= 0) continue;
          if (zero_area[h] && untouched(h))
            tri_orient[h] = orient;  // adopted
          else if ((tri_orient[h] != 0) != orient)
            continue;
          group[3 * h + static_cast<std::size_t>(k)] = id;
          stack.emplace_back(h, k);
        }
      }
    }
  for (std::size_t i = 0; i < 3 * nt; ++i)
    if (corners[i].valid && group[i] >= 0)
      sums[static_cast<std::size_t>(group[i])] += corners[i].weight * corners[i].t;
  std::vector<Eigen::Vector4d> out(3 * nt);
  for (std::size_t f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) {
      const std::size_t i = 3 * f + static_cast<std::size_t>(c);
      if (group[i] < 0) {  // a corner of a zero-UV-area triangle that no group reached
        out[i] = Eigen::Vector4d(1, 0, 0, -1);
        continue;
      }
      const std::size_t g = static_cast<std::size_t>(group[i]);
      const Vec3 n =
          m.normals[static_cast<std::size_t>(m.triangles[f][static_cast<std::size_t>(c)])]
              .normalized();
      Vec3 t = sums[g];
      t -= n * n.dot(t);
      t = t.squaredNorm() > 0 ? Vec3(t.normalized()) : n.unitOrthogonal();
      out[i] = Eigen::Vector4d(t.x(), t.y(), t.z(), group_orient[g] ? 1.0 : -1.0);
    }
  return out;
}

}  // namespace wrinkle::texture
