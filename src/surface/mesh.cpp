#include "wrinkle/surface/mesh.hpp"

#include <array>
#include <cmath>
#include <string>

#include "wrinkle/core/error.hpp"

namespace wrinkle::surface {
namespace {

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
    const auto& t = mesh_->corner_tangents;
    if (t.empty() || mesh_->normals.empty()) return std::nullopt;
    const std::size_t c = 3 * face_;
    const double a = 1 - u - v;
    TangentSpace s;
    s.N = a * N(0) + u * N(1) + v * N(2);
    s.T = a * t[c].head<3>() + u * t[c + 1].head<3>() + v * t[c + 2].head<3>();
    s.w = a * t[c].w() + u * t[c + 1].w() + v * t[c + 2].w();
    return s;
  }

  ShadingSample shading(double u, double v) const override {
    if (!shaded()) return Surface::shading(u, v);
    const Vec3 &a = N(0), &b = N(1), &c = N(2);
    const Vec3 du = b - a, dv = c - a;
    const Vec3 m = a + u * du + v * dv;
    const double len = m.norm();
    ShadingSample s;
    s.n = m / len;
    s.n_u = (du - s.n * s.n.dot(du)) / len;
    s.n_v = (dv - s.n * s.n.dot(dv)) / len;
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

std::vector<SurfacePtr> mesh_faces(std::shared_ptr<const TriangleMesh> mesh,
                                   const std::string& name) {
  // The interpolation takes unit vertex normals: normalize a copy if they are not.
  for (const Vec3& n : mesh->normals)
    if (std::abs(n.squaredNorm() - 1) > 1e-12 && n.allFinite() && n.squaredNorm() > 0) {
      auto unit = std::make_shared<TriangleMesh>(*mesh);
      for (Vec3& x : unit->normals)
        if (x.allFinite() && x.squaredNorm() > 0) x.normalize();
      mesh = std::move(unit);
      break;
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
