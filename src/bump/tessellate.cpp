#include "wrinkle/bump/tessellate.hpp"

#include <algorithm>
#include <stdexcept>

#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/limits.hpp"

namespace wrinkle::bump {

void tessellate_grid(const SurfaceSet& surface, const TessellateOptions& o, Tessellation& t) {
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
  // Cleared, not replaced: a reused Tessellation keeps its capacity.
  t.face.clear(), t.parameter.clear(), t.mesh.triangles.clear();
  t.mesh.positions.clear(), t.mesh.normals.clear(), t.mesh.uvs.clear();
  std::vector<int> index(static_cast<std::size_t>((N + 1) * (M + 1)), -1);
  for (int f = 0; f < surface.face_count(); ++f) {
    const Domain d = surface.face(f).domain();
    const int base = static_cast<int>(t.parameter.size());
    std::fill(index.begin(), index.end(), -1);
    for (int j = 0; j <= M; ++j)
      for (int i = 0; i <= N; ++i) {
        if (triangles && i + j > N) continue;
        index[static_cast<std::size_t>(j * (N + 1) + i)] =
            static_cast<int>(t.parameter.size()) - base;
        // The last row and column are the domain's ends exactly (u0 + extent can round past u1).
        t.parameter.emplace_back(i == N ? d.u1 : d.u0 + d.u_extent() * i / N,
                                 j == M ? d.v1 : d.v0 + d.v_extent() * j / M);
        t.face.push_back(f);
      }
    const auto at = [&](int i, int j) {
      return base + index[static_cast<std::size_t>(j * (N + 1) + i)];
    };
    for (int j = 0; j < M; ++j)
      for (int i = 0; i < N; ++i) {
        if (triangles && i + j >= N) continue;
        t.mesh.triangles.push_back({at(i, j), at(i + 1, j),
                                    triangles && i + j + 1 == N ? at(i, j + 1) : at(i + 1, j + 1)});
        if (!triangles || i + j + 1 < N)
          t.mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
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
  {
    // What the mesh will hold, checked against the memory budget before anything is made (a
    // cube at resolution 4096 is 10⁸ vertices): per vertex its (u, v) and face (20 B), position,
    // normal and uv (64 B) and the batch's u, v, points (40 B); per triangle 12 B.
    const TessellationSize n = tessellation_size(surface, o);
    check_memory(n.vertices * 124 + n.triangles * 12,
                 "tessellate: " + std::to_string(n.vertices) + " vertices and " +
                     std::to_string(n.triangles) + " triangles");
  }
  Tessellation t = tessellate_grid(surface, o);
  const std::size_t n = t.parameter.size();
  std::vector<double> u(n), v(n);
  for (std::size_t k = 0; k < n; ++k) u[k] = t.parameter[k].x(), v[k] = t.parameter[k].y();
  t.mesh.uvs = t.parameter;
  t.mesh.positions.resize(n);
  t.mesh.normals.resize(n);
  const DisplacementPtr bump = o.bump ? o.bump : std::make_shared<Constant>(0.0);
  const NormalMethod method = o.bump ? o.method : NormalMethod::none;
  std::vector<Vec3> points(n);
  displace_batch(surface, bump, t.face, u, v, method, points, t.mesh.normals);
  if (o.displace) {
    t.mesh.positions = std::move(points);
  } else {
    displace_batch(surface, bump, t.face, u, v, NormalMethod::none, t.mesh.positions, {});
  }
  return t;
}

}  // namespace wrinkle::bump
