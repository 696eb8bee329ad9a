#include "wrinkle/bump/tessellate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "../core/detail/memory.hpp"
#include "../core/detail/parallel.hpp"
#include "detail/batch.hpp"
#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/limits.hpp"

namespace wrinkle::bump {

Atlas::Atlas(const SurfaceSet& surface, const AtlasOptions& o) : faces_(surface.faces) {
  if (faces_.empty()) throw ArgumentError("atlas: the surface has no faces");
  if (o.size < 16 || o.size > 65536)
    throw ArgumentError("atlas: the size must be from 16 to 65536 texels, got " +
                        std::to_string(o.size));
  if (o.gutter < 0) throw ArgumentError("atlas: the gutter must be at least 0 texels");
  domain_ = faces_[0]->domain();
  if (faces_[0]->texture_coordinates(domain_.u0, domain_.v0)) {
    kind_ = Kind::surface;
  } else if (faces_.size() == 1) {
    kind_ = Kind::domain;
  } else {
    kind_ = Kind::generated;
    const auto F = static_cast<double>(faces_.size());
    columns_ = static_cast<int>(std::ceil(std::sqrt(F)));
    const int cell = o.size / columns_, chart = cell - 2 * o.gutter;
    if (chart < 1)
      throw ArgumentError("atlas: " + std::to_string(faces_.size()) + " charts with a gutter of " +
                          std::to_string(o.gutter) + " texels do not fit in " +
                          std::to_string(o.size) + " x " + std::to_string(o.size) + " texels");
    cell_ = static_cast<double>(cell) / o.size;
    inset_ = static_cast<double>(o.gutter) / o.size;
    chart_ = static_cast<double>(chart) / o.size;
  }
}

UVSample Atlas::at(int face, double u, double v) const {
  const Surface& f = *faces_[static_cast<std::size_t>(face)];
  if (kind_ == Kind::surface) return *f.texture_coordinates(u, v);
  const Domain d = f.domain();
  const double su = 1 / d.u_extent(), sv = 1 / d.v_extent();
  const double x = (u - d.u0) * su, y = (v - d.v0) * sv;
  UVSample s;
  if (kind_ == Kind::domain) {
    s.st = Vec2(x, y), s.st_u = Vec2(su, 0), s.st_v = Vec2(0, sv);
    return s;
  }
  const int col = face % columns_, row = face / columns_;
  const double x0 = col * cell_ + inset_, y0 = row * cell_ + inset_;
  s.st = Vec2(x0 + x * chart_, y0 + y * chart_);
  s.st_u = Vec2(chart_ * su, 0), s.st_v = Vec2(0, chart_ * sv);
  return s;
}

namespace {

// Whether (u, v) lies on the border of face f's domain (where another face, or the face's own
// other side, can meet it). Grid points on a border are the domain's ends exactly, or for a
// triangle's hypotenuse i + j = N within rounding.
bool on_border(const SurfaceSet& s, int f, const Vec2& uv) {
  const Surface& face = *s.faces[static_cast<std::size_t>(f)];
  const Domain d = face.domain();
  if (uv.x() == d.u0 || uv.y() == d.v0) return true;
  if (face.triangular()) return uv.x() + uv.y() >= 1 - 1e-12;
  return uv.x() == d.u1 || uv.y() == d.v1;
}

struct UnionFind {
  std::vector<std::size_t> parent;
  std::size_t find(std::size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  }
  void join(std::size_t a, std::size_t b) {  // the smaller index is the root
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Welds t in place (see the header): border points within `tol` of each other share the
// position of the lowest-numbered; they merge into one vertex where normal (within 1e-9) and
// texture coordinates (within 1e-12) agree too. Triangles that collapse are dropped.
void weld(const SurfaceSet& s, Tessellation& t) {
  std::vector<Vec3>& P = t.mesh.positions;
  const std::size_t n = P.size();
  if (n == 0) return;
  Vec3 lo = P[0], hi = P[0];
  for (const Vec3& p : P) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double tol = 1e-9 * std::max((hi - lo).norm(), 1e-300);
  UnionFind uf;
  detail::resize_populated(uf.parent, n);
  std::iota(uf.parent.begin(), uf.parent.end(), std::size_t{0});
  // A hash grid of cell `tol` over the border points: a point's matches lie in the 27 cells
  // around its own.
  const auto cell = [&](const Vec3& p) {
    return Eigen::Vector3<std::int64_t>(
        static_cast<std::int64_t>(std::floor((p.x() - lo.x()) / tol)),
        static_cast<std::int64_t>(std::floor((p.y() - lo.y()) / tol)),
        static_cast<std::int64_t>(std::floor((p.z() - lo.z()) / tol)));
  };
  const auto key = [](const Eigen::Vector3<std::int64_t>& c) {
    return static_cast<std::uint64_t>(c.x()) * 0x9E3779B97F4A7C15ull ^
           static_cast<std::uint64_t>(c.y()) * 0xC2B2AE3D27D4EB4Full ^
           static_cast<std::uint64_t>(c.z()) * 0x165667B19E3779F9ull;
  };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  std::vector<unsigned char> border(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (!on_border(s, t.face[k], t.parameter[k])) continue;
    border[k] = 1;
    const auto c = cell(P[k]);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = grid.find(key(c + Eigen::Vector3<std::int64_t>(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (const std::size_t m : it->second)
            if ((P[m] - P[k]).norm() <= tol) uf.join(m, k);
        }
    grid[key(c)].push_back(k);
  }
  // Each welded point takes its group's first position; vertices merge where normal and uv
  // agree with an earlier kept member of the group.
  std::vector<std::size_t> index;
  detail::resize_populated(index, n);
  std::unordered_map<std::size_t, std::vector<std::size_t>> kept;  // group root → kept members
  std::vector<std::size_t> order;                                  // the kept vertices, in order
  detail::reserve_populated(order, n);
  const bool normals = !t.mesh.normals.empty(), uvs = !t.mesh.uvs.empty();
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t r = border[k] ? uf.find(k) : k;
    if (r != k) {
      P[k] = P[r];
      bool merged = false;
      for (const std::size_t m : kept[r]) {
        const bool same_n = !normals || (t.mesh.normals[m] - t.mesh.normals[k]).norm() <= 1e-9;
        const bool same_uv = !uvs || (t.mesh.uvs[m] - t.mesh.uvs[k]).cwiseAbs().maxCoeff() <= 1e-12;
        if (same_n && same_uv) {
          index[k] = index[m], merged = true;
          break;
        }
      }
      if (merged) continue;
    }
    index[k] = order.size();
    order.push_back(k);
    if (border[k]) kept[r].push_back(k);
  }
  const auto gather = [&](auto& v) {
    if (v.empty()) return;
    std::remove_reference_t<decltype(v)> out;
    detail::reserve_populated(out, order.size());
    for (const std::size_t k : order) out.push_back(v[k]);
    v = std::move(out);
  };
  gather(P), gather(t.mesh.normals), gather(t.mesh.uvs), gather(t.face), gather(t.parameter);
  std::size_t w = 0;
  for (std::size_t i = 0; i < t.mesh.triangles.size(); ++i) {
    std::array<int, 3> tri;
    for (int c = 0; c < 3; ++c)
      tri[static_cast<std::size_t>(c)] = static_cast<int>(
          index[static_cast<std::size_t>(t.mesh.triangles[i][static_cast<std::size_t>(c)])]);
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;  // collapsed
    t.mesh.triangles[w] = tri;
    t.triangle_face[w] = t.triangle_face[i];
    t.corner_parameter[w] = t.corner_parameter[i];
    ++w;
  }
  t.mesh.triangles.resize(w), t.triangle_face.resize(w), t.corner_parameter.resize(w);
}

}  // namespace

void tessellate_grid(const SurfaceSet& surface, const TessellateOptions& o, Tessellation& t) {
  const detail::ThreadScope scope(o.threads);
  t.triangle_face.clear(), t.corner_parameter.clear();
  if (o.resolution < 1 || o.resolution > 4096)
    throw ArgumentError("tessellate: resolution must be from 1 to 4096, got " +
                        std::to_string(o.resolution));
  if (o.displace && !o.bump) throw ArgumentError("tessellate: displacing needs a bump");
  if (o.resolution_v < 0 || o.resolution_v > 4096)
    throw ArgumentError("tessellate: resolution_v must be from 0 to 4096, got " +
                        std::to_string(o.resolution_v));
  const int N = o.resolution;
  const bool triangles = surface.face_count() > 0 && surface.triangular(0);
  const int M = triangles || o.resolution_v == 0 ? N : o.resolution_v;  // cells along v
  // Face after face: its vertices row by row (j = 0 … M; a triangular face's row j has N + 1 − j,
  // i + j ≤ N), then its cells' triangles row by row (a triangular face's row j has 2 (N − j) − 1).
  // Every row's place follows from j alone, so the rows are filled in parallel, in pieces fixed
  // by the sizes (the same mesh at any thread count).
  const auto n = static_cast<std::size_t>(N), m = static_cast<std::size_t>(M);
  const std::size_t face_vertices = triangles ? (n + 1) * (n + 2) / 2 : (n + 1) * (m + 1);
  const std::size_t face_triangles = triangles ? n * n : 2 * n * m;
  const auto row_start = [&](std::size_t j) {  // the first vertex of row j in its face
    return triangles ? j * (2 * n + 3 - j) / 2 : j * (n + 1);  // Σ of N + 1 − j' over j' < j
  };
  const auto faces = static_cast<std::size_t>(surface.face_count());
  std::vector<Domain> domains(faces);
  for (std::size_t f = 0; f < faces; ++f) domains[f] = surface.face(static_cast<int>(f)).domain();
  // Cleared, not replaced: a reused Tessellation keeps its capacity.
  t.face.clear(), t.parameter.clear(), t.mesh.triangles.clear();
  t.mesh.positions.clear(), t.mesh.normals.clear(), t.mesh.uvs.clear();
  detail::resize_populated(t.parameter, faces * face_vertices);
  detail::resize_populated(t.face, faces * face_vertices);
  detail::resize_populated(t.mesh.triangles, faces * face_triangles);
  const int threads = thread_count();
  const std::size_t rows_per_piece = std::max<std::size_t>(1, 16384 / (n + 1));
  detail::parallel_pieces(
      faces * (m + 1), rows_per_piece, threads, [&](std::size_t a, std::size_t b) {
        for (std::size_t r = a; r < b; ++r) {
          const std::size_t f = r / (m + 1), j = r % (m + 1);
          const Domain& d = domains[f];
          const int jj = static_cast<int>(j);
          std::size_t k = f * face_vertices + row_start(j);
          const int last = triangles ? N - jj : N;
          for (int i = 0; i <= last; ++i, ++k) {
            // The last row and column are the domain's ends exactly (u0 + extent can round past u1).
            t.parameter[k] = Vec2(i == N ? d.u1 : d.u0 + d.u_extent() * i / N,
                                  jj == M ? d.v1 : d.v0 + d.v_extent() * jj / M);
            t.face[k] = static_cast<int>(f);
          }
        }
      });
  detail::parallel_pieces(faces * m, rows_per_piece, threads, [&](std::size_t a, std::size_t b) {
    for (std::size_t r = a; r < b; ++r) {
      const std::size_t f = r / m, j = r % m;
      const int base = static_cast<int>(f * face_vertices);
      const auto at = [&](std::size_t i, std::size_t jr) {
        return base + static_cast<int>(row_start(jr) + i);
      };
      // Row j's first triangle: rows before it hold 2N each, or 2 (N − j') − 1 (Σ = j (2N − j)).
      std::size_t w = f * face_triangles + (triangles ? j * (2 * n - j) : 2 * n * j);
      const std::size_t cells = triangles ? n - j : n;
      for (std::size_t i = 0; i < cells; ++i) {
        t.mesh.triangles[w++] = {at(i, j), at(i + 1, j),
                                 triangles && i + j + 1 == n ? at(i, j + 1) : at(i + 1, j + 1)};
        if (!triangles || i + j + 1 < n)
          t.mesh.triangles[w++] = {at(i, j), at(i + 1, j + 1), at(i, j + 1)};
      }
    }
  });
}

TessellationSize tessellation_size(const SurfaceSet& surface, const TessellateOptions& o) {
  if (o.resolution < 1 || o.resolution > 4096 || o.resolution_v < 0 || o.resolution_v > 4096)
    return {};
  const std::size_t N = static_cast<std::size_t>(o.resolution);
  const std::size_t faces = static_cast<std::size_t>(surface.face_count());
  if (faces > 0 && surface.triangular(0)) return {faces * (N + 1) * (N + 2) / 2, faces * N * N};
  const std::size_t M = o.resolution_v > 0 ? static_cast<std::size_t>(o.resolution_v) : N;
  return {faces * (N + 1) * (M + 1), faces * 2 * N * M};
}

Tessellation tessellate_grid(const SurfaceSet& surface, const TessellateOptions& o) {
  Tessellation t;
  tessellate_grid(surface, o, t);
  return t;
}

Tessellation tessellate(const SurfaceSet& surface, const TessellateOptions& o) {
  const detail::ThreadScope scope(o.threads);
  {
    // What the mesh will hold, checked against the memory budget before anything is made (a
    // cube at resolution 4096 is 10⁸ vertices): per vertex its (u, v) and face (20 B), position,
    // normal and uv (64 B) and the batch's u, v, points (40 B); per triangle 12 B.
    const TessellationSize n = tessellation_size(surface, o);
    check_memory(n.vertices * 124 + n.triangles * 12,
                 "tessellate: " + std::to_string(n.vertices) + " vertices and " +
                     std::to_string(n.triangles) + " triangles");
  }
  const Atlas atlas(surface, o.atlas);
  Tessellation t = tessellate_grid(surface, o);
  const std::size_t n = t.parameter.size();
  std::vector<double> u, v;
  detail::resize_populated(u, n), detail::resize_populated(v, n);
  for (std::size_t k = 0; k < n; ++k) u[k] = t.parameter[k].x(), v[k] = t.parameter[k].y();
  detail::resize_populated(t.mesh.uvs, n);
  detail::parallel_pieces(n, batch::kPiece, thread_count(), [&](std::size_t a, std::size_t b) {
    for (std::size_t k = a; k < b; ++k) t.mesh.uvs[k] = atlas.at(t.face[k], u[k], v[k]).st;
  });
  detail::resize_populated(t.triangle_face, t.mesh.triangles.size());
  detail::resize_populated(t.corner_parameter, t.mesh.triangles.size());
  for (std::size_t i = 0; i < t.mesh.triangles.size(); ++i) {
    const auto& tri = t.mesh.triangles[i];
    t.triangle_face[i] = t.face[static_cast<std::size_t>(tri[0])];
    for (std::size_t c = 0; c < 3; ++c)
      t.corner_parameter[i][c] = t.parameter[static_cast<std::size_t>(tri[c])];
  }
  detail::resize_populated(t.mesh.positions, n);
  detail::resize_populated(t.mesh.normals, n);
  const DisplacementPtr bump = o.bump ? o.bump : std::make_shared<Constant>(0.0);
  const NormalMethod method = o.bump ? o.method : NormalMethod::none;
  // The normals with the points they belong to: displaced ones when displacing, else the
  // surface's own (PointMode::surface), so that one pass gives both.
  displace_batch(surface, bump, t.face, u, v, method, t.mesh.positions, t.mesh.normals,
                 o.displace ? PointMode::displaced : PointMode::surface);
  if (o.weld) weld(surface, t);
  return t;
}

}  // namespace wrinkle::bump
