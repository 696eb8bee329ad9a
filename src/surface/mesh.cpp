#include "wrinkle/surface/mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "../core/detail/simd.hpp"
#include "wrinkle/core/error.hpp"

namespace wrinkle::surface {
namespace {

// The interpolated normal's n, n_u, n_v from the corner normals a, b, c at (u, v): the
// arithmetic of MeshTriangle::shading and of mesh_eval_chunk's vectorized loop, so that both
// round alike (x[k] is component k; the dot products sum as (x + y) + z).
[[gnu::always_inline]] inline void shading_lane(const double* a, const double* b, const double* c,
                                                double u, double v, double* n, double* n_u,
                                                double* n_v) {
  double du[3], dv[3], m[3];
  for (int k = 0; k < 3; ++k) du[k] = b[k] - a[k], dv[k] = c[k] - a[k];
  for (int k = 0; k < 3; ++k) m[k] = (a[k] + u * du[k]) + v * dv[k];
  const double len = std::sqrt((m[0] * m[0] + m[1] * m[1]) + m[2] * m[2]);
  for (int k = 0; k < 3; ++k) n[k] = m[k] / len;
  const double nu = (n[0] * du[0] + n[1] * du[1]) + n[2] * du[2];
  const double nv = (n[0] * dv[0] + n[1] * dv[1]) + n[2] * dv[2];
  for (int k = 0; k < 3; ++k)
    n_u[k] = (du[k] - n[k] * nu) / len, n_v[k] = (dv[k] - n[k] * nv) / len;
}

// The interpolated per-corner frame of MeshTriangle::tangent_space and PackedMesh's.
std::optional<TangentSpace> tangent_space_at(const TriangleMesh& m, std::size_t face, double u,
                                             double v) {
  const auto& t = m.corner_tangents;
  if (t.empty() || m.normals.empty()) return std::nullopt;
  const auto& tri = m.triangles[face];
  const auto N = [&](int k) -> const Vec3& {
    return m.normals[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
  };
  const std::size_t c = 3 * face;
  const double a = 1 - u - v;
  TangentSpace s;
  s.N = a * N(0) + u * N(1) + v * N(2);
  s.T = a * t[c].head<3>() + u * t[c + 1].head<3>() + v * t[c + 2].head<3>();
  s.w = a * t[c].w() + u * t[c + 1].w() + v * t[c + 2].w();
  return s;
}

// Corner normals gathered per lane (x[corner][component][lane]), then shading_lane per lane.
struct CornerChunk {
  alignas(64) double x[3][3][kChunk];
};

WRINKLE_CLONES void shading_soa(const CornerChunk& __restrict c, const double* __restrict u,
                                const double* __restrict v, int n, ShadingChunk& __restrict H) {
  for (int i = 0; i < n; ++i) {
    const double a[3] = {c.x[0][0][i], c.x[0][1][i], c.x[0][2][i]};
    const double b[3] = {c.x[1][0][i], c.x[1][1][i], c.x[1][2][i]};
    const double d[3] = {c.x[2][0][i], c.x[2][1][i], c.x[2][2][i]};
    double nn[3], nu[3], nv[3];
    shading_lane(a, b, d, u[i], v[i], nn, nu, nv);
    for (int k = 0; k < 3; ++k) H.n[k][i] = nn[k], H.n_u[k][i] = nu[k], H.n_v[k][i] = nv[k];
  }
}

class MeshTriangle final : public Surface {
 public:
  MeshTriangle(std::shared_ptr<const TriangleMesh> mesh, std::size_t face)
      : mesh_(std::move(mesh)), face_(face), tri_(mesh_->triangles[face]) {}

  SurfaceSample eval(double u, double v) const override {
    SurfaceSample s;
    const Vec3 &a = P(0), &b = P(1), &c = P(2);
    s.p_u = b - a, s.p_v = c - a;
    s.p = a + u * s.p_u + v * s.p_v;
    return s;
  }
  void eval_chunk(const double* u, const double* v, int n, SampleChunk& out) const override {
    const Vec3 &a = P(0), &b = P(1), &c = P(2);
    const Vec3 pu = b - a, pv = c - a;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < n; ++i) {
        out.p[k][i] = a[k] + u[i] * pu[k] + v[i] * pv[k];
        out.p_u[k][i] = pu[k], out.p_v[k][i] = pv[k];
        out.p_uu[k][i] = out.p_uv[k][i] = out.p_vv[k][i] = 0;
      }
  }
  Domain domain() const override { return {0, 1, 0, 1}; }
  std::string type() const override { return "mesh"; }
  bool triangular() const override { return true; }
  bool shaded() const override { return !mesh_->normals.empty(); }

  std::optional<UVSample> texture_coordinates(double u, double v) const override {
    if (mesh_->uvs.empty()) return std::nullopt;
    const Vec2 &a = T(0), &b = T(1), &c = T(2);
    UVSample s;
    s.st_u = b - a, s.st_v = c - a;
    s.st = a + u * s.st_u + v * s.st_v;
    return s;
  }

  std::optional<TangentSpace> tangent_space(double u, double v) const override {
    return tangent_space_at(*mesh_, face_, u, v);
  }

  ShadingSample shading(double u, double v) const override {
    if (!shaded()) return Surface::shading(u, v);
    ShadingSample s;
    shading_lane(N(0).data(), N(1).data(), N(2).data(), u, v, s.n.data(), s.n_u.data(),
                 s.n_v.data());
    return s;
  }

 private:
  const Vec3& P(int k) const { return mesh_->positions[at(k)]; }
  const Vec3& N(int k) const { return mesh_->normals[at(k)]; }
  const Vec2& T(int k) const { return mesh_->uvs[at(k)]; }
  std::size_t at(int k) const {
    return static_cast<std::size_t>(tri_[static_cast<std::size_t>(k)]);
  }

  std::shared_ptr<const TriangleMesh> mesh_;
  std::size_t face_;
  std::array<int, 3> tri_;
};

}  // namespace

namespace {
bool unit(const Vec3& n) {
  return !(std::abs(n.squaredNorm() - 1) > 1e-12 && n.allFinite() && n.squaredNorm() > 0);
}
}  // namespace

void normalize_vertex_normals(TriangleMesh& mesh) {
  for (Vec3& n : mesh.normals)
    if (!unit(n)) n.normalize();
}

PackedMesh::PackedMesh(std::shared_ptr<const TriangleMesh> mesh) : mesh_(std::move(mesh)) {
  const TriangleMesh& m = *mesh_;
  const std::size_t nv = m.positions.size();
  if ((!m.normals.empty() && m.normals.size() != nv) || (!m.uvs.empty() && m.uvs.size() != nv))
    throw MeshError(
        "packed mesh: normals and texture coordinates must be absent or one per vertex");
  for (const auto& t : m.triangles)
    for (const int x : t)
      if (x < 0 || static_cast<std::size_t>(x) >= nv)
        throw MeshError("packed mesh: a triangle names vertex " + std::to_string(x) + " of " +
                        std::to_string(nv));
  vertices_.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    Vertex& x = vertices_[i];
    for (int k = 0; k < 3; ++k) x.p[k] = m.positions[i][k];
    for (int k = 0; k < 3; ++k) x.n[k] = m.normals.empty() ? 0.0 : m.normals[i][k];
    for (int k = 0; k < 2; ++k) x.st[k] = m.uvs.empty() ? 0.0 : m.uvs[i][k];
  }
}

std::optional<TangentSpace> PackedMesh::tangent_space(int face, double u, double v) const {
  return tangent_space_at(*mesh_, static_cast<std::size_t>(face), u, v);
}

void PackedMesh::eval_chunk(const int* face, const double* u, const double* v, int n,
                            SampleChunk& S, ShadingChunk* H, TextureChunk* T) const {
  const TriangleMesh& mesh = *mesh_;
  const bool shaded = H && !mesh.normals.empty(), textured = T && !mesh.uvs.empty();
  CornerChunk normals;
  // Consecutive points often share a triangle (a rendered row's fragments), whose corners are
  // then found once.
  const Vertex* c[3] = {nullptr, nullptr, nullptr};
  int last = -1;
  for (int i = 0; i < n; ++i) {
    if (face[i] != last) {
      last = face[i];
      const auto& t = mesh.triangles[static_cast<std::size_t>(last)];
      for (int k = 0; k < 3; ++k)
        c[k] = &vertices_[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
    }
    for (int k = 0; k < 3; ++k) {
      const double pu = c[1]->p[k] - c[0]->p[k], pv = c[2]->p[k] - c[0]->p[k];
      S.p[k][i] = (c[0]->p[k] + u[i] * pu) + v[i] * pv;
      S.p_u[k][i] = pu, S.p_v[k][i] = pv;
    }
    if (shaded)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) normals.x[j][k][i] = c[j]->n[k];
    if (textured)
      for (int k = 0; k < 2; ++k) {
        const double su = c[1]->st[k] - c[0]->st[k], sv = c[2]->st[k] - c[0]->st[k];
        T->st[k][i] = (c[0]->st[k] + u[i] * su) + v[i] * sv, T->st_u[k][i] = su, T->st_v[k][i] = sv;
      }
  }
  for (int k = 0; k < 3; ++k) {
    std::fill_n(S.p_uu[k], n, 0.0), std::fill_n(S.p_uv[k], n, 0.0), std::fill_n(S.p_vv[k], n, 0.0);
  }
  if (shaded) shading_soa(normals, u, v, n, *H);
}

std::vector<SurfacePtr> mesh_faces(std::shared_ptr<const TriangleMesh> mesh,
                                   const std::string& name) {
  // The interpolation takes unit vertex normals: normalize a copy if they are not.
  if (!std::all_of(mesh->normals.begin(), mesh->normals.end(), unit)) {
    auto copy = std::make_shared<TriangleMesh>(*mesh);
    normalize_vertex_normals(*copy);
    mesh = std::move(copy);
  }
  const TriangleMesh& m = *mesh;
  const std::size_t nv = m.positions.size();
  if (m.triangles.empty()) throw MeshError(name + ": the mesh has no triangles");
  if (!m.normals.empty() && m.normals.size() != nv)
    throw MeshError(name + ": " + std::to_string(m.normals.size()) + " normals for " +
                    std::to_string(nv) + " vertices (none, or one per vertex)");
  if (!m.corner_tangents.empty() && m.corner_tangents.size() != 3 * m.triangles.size())
    throw MeshError(name + ": " + std::to_string(m.corner_tangents.size()) +
                    " corner tangents for " + std::to_string(m.triangles.size()) +
                    " triangles (none, or three per triangle)");
  if (!m.uvs.empty() && m.uvs.size() != nv)
    throw MeshError(name + ": " + std::to_string(m.uvs.size()) + " texture coordinates for " +
                    std::to_string(nv) + " vertices (none, or one per vertex)");
  for (std::size_t v = 0; v < nv; ++v) {
    if (!m.positions[v].allFinite() || (!m.normals.empty() && !m.normals[v].allFinite()) ||
        (!m.uvs.empty() && !m.uvs[v].allFinite()))
      throw MeshError(name + ": vertex " + std::to_string(v) +
                      " has a non-finite position, normal or texture coordinate");
    if (!m.normals.empty() && m.normals[v].squaredNorm() == 0)
      throw MeshError(name + ": vertex " + std::to_string(v) + " has a zero normal");
  }
  std::vector<SurfacePtr> faces;
  faces.reserve(m.triangles.size());
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    for (const int v : m.triangles[f])
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw MeshError(name + ": triangle " + std::to_string(f) + " names vertex " +
                        std::to_string(v) + " of " + std::to_string(nv));
    if (!m.normals.empty()) {
      Vec3 sum = Vec3::Zero();
      for (const int v : m.triangles[f]) sum += m.normals[static_cast<std::size_t>(v)].normalized();
      for (const int v : m.triangles[f])
        if (!(m.normals[static_cast<std::size_t>(v)].dot(sum) > 0))
          throw MeshError(name + ": triangle " + std::to_string(f) +
                          " has vertex normals more than 90° from their mean (its interpolated "
                          "normal can vanish)");
    }
    faces.push_back(std::make_shared<MeshTriangle>(mesh, f));
  }
  return faces;
}

}  // namespace wrinkle::surface
