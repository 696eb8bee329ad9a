#include "wrinkle/texture/tangents.hpp"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>

#include "../core/detail/memory.hpp"
#include "../core/detail/parallel.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/math.hpp"
#include "wrinkle/core/threads.hpp"

namespace wrinkle::texture {
namespace {

// The reference computes in single precision; its yes/no decisions (is this UV area zero,
// which way is it oriented, which quad diagonal) are taken here in the same float arithmetic,
// so that a mesh on the edge of a decision goes the way it goes there. The tangent directions
// themselves are computed in double.
bool not_zero(float x) { return std::fabs(x) > FLT_MIN; }

struct TriangleInfo {
  Vec3 os = Vec3::Zero();  // σ ∂p/∂u direction (σ the orientation sign), unit or zero
  float uv_area2 = 0;      // signed, twice the UV area (float, as the reference)
  bool orient = false;     // orientation preserving (uv_area2 > 0)
  bool any = true;         // "group with any": no usable tangent of its own
  std::array<int, 3> group{-1, -1, -1};
  std::array<int, 3> neighbor{-1, -1, -1};  // across edge c (corner c to c + 1)
};

// Vertices equal in position, normal and UV are one vertex; the representative is the
// lowest index among them. Sorted by a hash of the values (with −0 as +0, which compare
// equal), then compared exactly within each run of one hash.
std::vector<int> weld_by_value(const TriangleMesh& m) {
  const std::size_t nv = m.positions.size();
  const auto values = [&](std::size_t v) {
    const Vec3& p = m.positions[v];
    const Vec3& n = m.normals[v];
    const Vec2& w = m.uvs[v];
    return std::array<double, 8>{p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), w.x(), w.y()};
  };
  std::vector<std::pair<std::uint64_t, int>> order;
  detail::resize_populated(order, nv);
  for (std::size_t v = 0; v < nv; ++v) {
    std::uint64_t h = 0x9e3779b97f4a7c15u;
    for (const double x : values(v)) {
      const double y = x == 0 ? 0.0 : x;
      std::uint64_t bits;
      std::memcpy(&bits, &y, sizeof bits);
      h = (h ^ bits) * 0xff51afd7ed558ccdu;
      h ^= h >> 32;
    }
    order[v] = {h, static_cast<int>(v)};
  }
  std::sort(order.begin(), order.end());
  std::vector<int> weld(nv);
  for (std::size_t i = 0; i < nv;) {
    std::size_t end = i;
    while (end < nv && order[end].first == order[i].first) ++end;
    for (std::size_t a = i; a < end; ++a) {  // a run of one hash: almost always one vertex
      const std::size_t v = static_cast<std::size_t>(order[a].second);
      weld[v] = static_cast<int>(v);
      for (std::size_t b = i; b < a; ++b)
        if (values(static_cast<std::size_t>(order[b].second)) == values(v)) {
          weld[v] = weld[static_cast<std::size_t>(order[b].second)];
          break;
        }
    }
    i = end;
  }
  return weld;
}

Vec3 normalized_or_zero(const Vec3& v) {
  const double n = v.norm();
  return n > 0 ? Vec3(v / n) : Vec3::Zero();
}

}  // namespace

std::vector<Eigen::Vector4d> mikktspace_tangents(const TriangleMesh& m) {
  if (m.normals.size() != m.positions.size() || m.uvs.size() != m.positions.size())
    throw ArgumentError("mikktspace_tangents: the mesh needs one normal and one UV per vertex");
  if (!m.faces.empty() && m.faces.size() != m.triangles.size())
    throw ArgumentError("mikktspace_tangents: the mesh has " + std::to_string(m.faces.size()) +
                        " face numbers for " + std::to_string(m.triangles.size()) +
                        " triangles (none, or one per triangle)");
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
  const std::vector<int> weld = weld_by_value(m);
  const auto vertex = [&](std::size_t f, int c) {
    return static_cast<std::size_t>(m.triangles[f][static_cast<std::size_t>(c)]);
  };
  const auto W = [&](std::size_t f, int c) { return weld[vertex(f, c)]; };
  const auto normal = [&](std::size_t f, int c) -> Vec3 {
    return m.normals[vertex(f, c)].normalized();
  };

  // Quads: two consecutive triangles with one face number, and no third.
  std::vector<long long> partner;
  detail::assign_populated(partner, nt, -1LL);
  if (!m.faces.empty())
    for (std::size_t f = 0; f + 1 < nt; ++f)
      if (m.faces[f] == m.faces[f + 1] && (f == 0 || m.faces[f - 1] != m.faces[f]) &&
          (f + 2 == nt || m.faces[f + 2] != m.faces[f])) {
        partner[f] = static_cast<long long>(f + 1), partner[f + 1] = static_cast<long long>(f);
        ++f;
      }

  // Degenerate triangles (two corners at one position, compared in float as the reference
  // compares them) take part in nothing; the good ones keep their order.
  const auto same_position = [&](std::size_t a, std::size_t b) {
    return m.positions[a].cast<float>() == m.positions[b].cast<float>();
  };
  std::vector<char> degenerate(nt);
  std::vector<std::size_t> good;
  detail::reserve_populated(good, nt);
  for (std::size_t f = 0; f < nt; ++f) {
    const std::size_t a = vertex(f, 0), b = vertex(f, 1), c = vertex(f, 2);
    degenerate[f] = same_position(a, b) || same_position(a, c) || same_position(b, c);
    if (!degenerate[f]) good.push_back(f);
  }

  std::vector<TriangleInfo> info;
  detail::resize_populated(info, nt);
  detail::parallel_pieces(good.size(), 1 << 14, thread_count(), [&](std::size_t a, std::size_t b) {
    for (std::size_t g = a; g < b; ++g) {
      const std::size_t f = good[g];
      TriangleInfo& t = info[f];
      const Vec3 p0 = m.positions[vertex(f, 0)];
      const Vec2 w0 = m.uvs[vertex(f, 0)];
      const Vec3 d1 = m.positions[vertex(f, 1)] - p0, d2 = m.positions[vertex(f, 2)] - p0;
      const Vec2 t1 = m.uvs[vertex(f, 1)] - w0, t2 = m.uvs[vertex(f, 2)] - w0;
      // The decisions, in float as the reference takes them.
      float fp[3][3], ft[3][2];
      for (int c = 0; c < 3; ++c) {
        for (int i = 0; i < 3; ++i) fp[c][i] = static_cast<float>(m.positions[vertex(f, c)][i]);
        for (int i = 0; i < 2; ++i) ft[c][i] = static_cast<float>(m.uvs[vertex(f, c)][i]);
      }
      const float t21x = ft[1][0] - ft[0][0], t21y = ft[1][1] - ft[0][1];
      const float t31x = ft[2][0] - ft[0][0], t31y = ft[2][1] - ft[0][1];
      float os2 = 0, ot2 = 0;
      for (int i = 0; i < 3; ++i) {
        const float d1i = fp[1][i] - fp[0][i], d2i = fp[2][i] - fp[0][i];
        const float os = t31y * d1i - t21y * d2i, ot = -t31x * d1i + t21x * d2i;
        os2 += os * os, ot2 += ot * ot;
      }
      t.uv_area2 = t21x * t31y - t21y * t31x;
      t.orient = t.uv_area2 > 0;
      if (not_zero(t.uv_area2)) {
        const float area = std::fabs(t.uv_area2);
        t.any = !(not_zero(std::sqrt(os2) / area) && not_zero(std::sqrt(ot2) / area));
      }
      // ∂p/∂u of the triangle, up to the positive factor 1/|det|, signed by the orientation (as
      // the reference scales it). The bitangent is not needed: B = w (n × T).
      t.os = (t.orient ? 1.0 : -1.0) * normalized_or_zero(d1 * t2.y() - d2 * t1.y());
    }
  });

  // A quad whose two triangles disagree in orientation takes the orientation of the one with
  // the larger UV area (the first if the second has no tangent of its own).
  for (std::size_t f = 0; f + 1 < nt; ++f) {
    if (partner[f] != static_cast<long long>(f + 1)) continue;
    TriangleInfo &a = info[f], &b = info[f + 1];
    if (!degenerate[f] && !degenerate[f + 1] && a.orient != b.orient) {
      const bool first = b.any || std::fabs(a.uv_area2) * 0.5f >= std::fabs(b.uv_area2) * 0.5f;
      (first ? b : a).orient = (first ? a : b).orient;
    }
  }

  // Neighbors across edges, among the good triangles. The reference sorts the edges by their
  // two welded vertices (lower first), then by triangle, and pairs each in that order with the
  // first later one that runs the other way and is still free. Here the edges are bucketed by
  // their lower vertex (a stable counting sort keeps triangle order) and each bucket sorted by
  // the higher: the same order, in linear time.
  const std::size_t nv = m.positions.size();
  struct Edge {
    std::uint32_t high, f;
    std::uint8_t c;
  };
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const std::size_t f : good)
    for (int c = 0; c < 3; ++c)
      ++start[static_cast<std::size_t>(std::min(W(f, c), W(f, (c + 1) % 3))) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<Edge> edges;
  detail::resize_populated(edges, start[nv]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const std::size_t f : good)
      for (int c = 0; c < 3; ++c) {
        const int a = W(f, c), b = W(f, (c + 1) % 3);
        edges[fill[static_cast<std::size_t>(std::min(a, b))]++] = {
            static_cast<std::uint32_t>(std::max(a, b)), static_cast<std::uint32_t>(f),
            static_cast<std::uint8_t>(c)};
      }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const auto first = edges.begin() + start[v], last = edges.begin() + start[v + 1];
    std::stable_sort(first, last, [](const Edge& x, const Edge& y) { return x.high < y.high; });
    for (auto e = first; e != last; ++e) {
      if (info[e->f].neighbor[e->c] >= 0) continue;
      const int from = W(e->f, e->c);
      for (auto o = e + 1; o != last && o->high == e->high; ++o)
        if (W(o->f, o->c) != from && info[o->f].neighbor[o->c] < 0) {
          info[e->f].neighbor[e->c] = static_cast<int>(o->f);
          info[o->f].neighbor[o->c] = static_cast<int>(e->f);
          break;
        }
    }
  }

  // Groups: the corners of one vertex reachable from each other across shared edges through
  // triangles of one orientation. A triangle with no tangent of its own starts no group; the
  // first group that reaches it takes it in (its orientation becomes the group's) and it adds
  // nothing to the sum. Groups start from corners in triangle order, as the reference's do.
  std::vector<char> group_orient;
  std::vector<std::pair<std::size_t, int>> stack;
  for (const std::size_t f0 : good)
    for (int c0 = 0; c0 < 3; ++c0) {
      if (info[f0].any || info[f0].group[static_cast<std::size_t>(c0)] >= 0) continue;
      const int id = static_cast<int>(group_orient.size());
      const bool orient = info[f0].orient;
      group_orient.push_back(orient);
      const int v = W(f0, c0);
      info[f0].group[static_cast<std::size_t>(c0)] = id;
      stack.assign(1, {f0, c0});
      while (!stack.empty()) {
        const auto [f, c] = stack.back();
        stack.pop_back();
        for (const int e : {c, (c + 2) % 3}) {  // the two edges of f at v
          const int g = info[f].neighbor[static_cast<std::size_t>(e)];
          if (g < 0) continue;
          const std::size_t h = static_cast<std::size_t>(g);
          TriangleInfo& t = info[h];
          int k = 0;
          while (k < 3 && W(h, k) != v) ++k;
          if (k == 3 || t.group[static_cast<std::size_t>(k)] >= 0) continue;
          if (t.any && t.group == std::array<int, 3>{-1, -1, -1}) t.orient = orient;  // adopted
          if (t.orient != orient) continue;
          t.group[static_cast<std::size_t>(k)] = id;
          stack.emplace_back(h, k);
        }
      }
    }

  // Each group's tangent: the angle-weighted sum of its triangles' σ ∂p/∂u, each projected
  // into the tangent plane of the vertex normal; an edge that projects to zero counts as
  // perpendicular to the other (as the reference's normalize-if-not-zero gives).
  std::vector<Vec3> sums(group_orient.size(), Vec3::Zero());
  for (const std::size_t f : good) {
    const TriangleInfo& t = info[f];
    if (t.any) continue;
    for (int c = 0; c < 3; ++c) {
      const int g = t.group[static_cast<std::size_t>(c)];
      if (g < 0) continue;
      const Vec3 n = normal(f, c), p = m.positions[vertex(f, c)];
      const Vec3 a = m.positions[vertex(f, (c + 2) % 3)] - p,
                 b = m.positions[vertex(f, (c + 1) % 3)] - p;
      const double cosine =
          std::clamp(normalized_or_zero(a - n * n.dot(a)).dot(normalized_or_zero(b - n * n.dot(b))),
                     -1.0, 1.0);
      sums[static_cast<std::size_t>(g)] +=
          std::acos(cosine) * normalized_or_zero(t.os - n * n.dot(t.os));
    }
  }

  // Output: each good corner its group's frame; a corner no group reaches keeps the
  // reference's default frame, T = (1, 0, 0), w = −1.
  std::vector<Eigen::Vector4d> out;
  detail::resize_populated(out, 3 * nt);  // uninitialized (Eigen), each written once below
  const auto writer = [&](std::size_t i) { return info[i / 3].group[i % 3]; };  // −1: none
  for (Vec3& t : sums) t = normalized_or_zero(t);
  detail::parallel_pieces(nt, 1 << 14, thread_count(), [&](std::size_t a, std::size_t b) {
    for (std::size_t f = a; f < b; ++f)
      for (std::size_t c = 0; c < 3; ++c) {
        const int g = degenerate[f] ? -1 : info[f].group[c];
        if (g < 0) {
          out[3 * f + c] = Eigen::Vector4d(1, 0, 0, -1);
          continue;
        }
        const Vec3& t = sums[static_cast<std::size_t>(g)];
        out[3 * f + c] = Eigen::Vector4d(t.x(), t.y(), t.z(),
                                         group_orient[static_cast<std::size_t>(g)] ? 1 : -1);
      }
  });
  // The reference keeps one frame per quad corner: a corner in both triangles of a quad that
  // two groups write gets the normalized mean, with the later group's sign; one written once
  // has that frame in both.
  const auto corner_in = [&](std::size_t g, std::size_t v) {
    for (std::size_t k = 0; k < 3; ++k)
      if (vertex(g, static_cast<int>(k)) == v) return static_cast<long long>(3 * g + k);
    return -1LL;
  };
  for (std::size_t f = 0; f + 1 < nt; ++f) {
    if (partner[f] != static_cast<long long>(f + 1) || degenerate[f] || degenerate[f + 1]) continue;
    for (std::size_t c = 0; c < 3; ++c) {
      const long long j = corner_in(f + 1, vertex(f, static_cast<int>(c)));
      if (j < 0) continue;
      const std::size_t i = 3 * f + c, k = static_cast<std::size_t>(j);
      if (writer(i) >= 0 && writer(k) >= 0 && out[i].head<3>() != out[k].head<3>()) {
        const Vec3 t = normalized_or_zero(Vec3(out[i].head<3>() + out[k].head<3>()));
        const double w = (writer(i) > writer(k) ? out[i] : out[k]).w();
        out[i] = out[k] = Eigen::Vector4d(t.x(), t.y(), t.z(), w);
      } else if (writer(i) >= 0 && writer(k) >= 0) {
        out[i].w() = out[k].w() = (writer(i) > writer(k) ? out[i] : out[k]).w();
      } else if (writer(i) >= 0 || writer(k) >= 0) {
        (writer(i) >= 0 ? out[k] : out[i]) = writer(i) >= 0 ? out[i] : out[k];
      }
    }
  }

  // Degenerate triangles copy the frame of the first good corner of the same welded vertex;
  // in a quad whose other triangle is good, they share its corners, and the corner the good
  // one lacks copies the good one's corner at the same position.
  std::vector<long long> first_good(nv, -1);
  for (const std::size_t f : good)
    for (int c = 0; c < 3; ++c) {
      long long& x = first_good[static_cast<std::size_t>(W(f, c))];
      if (x < 0) x = static_cast<long long>(3 * f + static_cast<std::size_t>(c));
    }
  for (std::size_t f = 0; f < nt; ++f) {
    if (!degenerate[f]) continue;
    const long long q = partner[f];
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t v = vertex(f, static_cast<int>(c));
      if (q >= 0 && !degenerate[static_cast<std::size_t>(q)]) {
        const std::size_t g = static_cast<std::size_t>(q);
        long long src = corner_in(g, v);
        for (std::size_t k = 0; src < 0 && k < 3; ++k)
          if (same_position(vertex(g, static_cast<int>(k)), v))
            src = static_cast<long long>(3 * g + k);
        if (src >= 0) out[3 * f + c] = out[static_cast<std::size_t>(src)];
      } else if (const long long src = first_good[static_cast<std::size_t>(weld[v])]; src >= 0) {
        out[3 * f + c] = out[static_cast<std::size_t>(src)];
      }
    }
  }
  return out;
}

}  // namespace wrinkle::texture
