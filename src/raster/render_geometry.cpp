// Geometry of a pass: the memory estimate, tessellation, vertex positions (displaced or not) in
// fixed blocks in parallel, window coordinates, bounding boxes.
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "../core/detail/memory.hpp"
#include "../core/detail/parallel.hpp"
#include "detail/pipeline.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/limits.hpp"

namespace wrinkle::detail::pipeline {

void Renderer::prepare() {
  const auto t0 = Clock::now();
  const Mat4 view_inv = pass_.view.inverse();
  eye_world_ = view_inv.block<3, 1>(0, 3);
  world_to_eye_ = pass_.view.block<3, 3>(0, 0);
  eye_to_world_ = world_to_eye_.inverse();
  inv_view_proj_ = (pass_.projection * pass_.view).inverse();
  // What the render will allocate, estimated before anything is: per vertex its parameter,
  // position, clip and window coordinates; per triangle its indices and set-up record; the
  // framebuffer; the shadow maps' depths (a float a texel, six faces for a point light). Over
  // the memory budget the scene is refused (core/limits.hpp).
  {
    double bytes =
        static_cast<double>(st_.width) * st_.height * (st_.target == RenderTarget::rgba8 ? 4 : 16);
    for (std::size_t oi = 0; oi < world_.objects.size(); ++oi) {
      const RenderObject& ob = world_.objects[oi];
      const double n = std::max(1, ob.resolution), m = ob.resolution_v > 0 ? ob.resolution_v : n;
      const double faces = std::max(1, ob.surface.face_count());
      bytes += faces * ((n + 1) * (m + 1) * 120.0 + 2 * n * m * 210.0);
    }
    for (const WorldLight& l : pass_.lights)
      if (l.shadow)
        bytes += (l.directional ? 1.0 : 6.0) * l.shadow_map_size * l.shadow_map_size * 4.0;
    check_memory(static_cast<std::size_t>(std::min(bytes, 1e18)),
                 "render: the scene (tessellations, framebuffer and shadow maps)");
  }
  objects_.resize(world_.objects.size());
  for (std::size_t oi = 0; oi < world_.objects.size(); ++oi) {
    const RenderObject& ob = world_.objects[oi];
    Prepared& P = objects_[oi];
    P.ob = &ob;
    P.env.reset(), P.mirror.reset();
    P.translucent = false;
    P.direct = false;
    if (static_cast<int>(oi) == pass_.exclude) {
      P.t.parameter.clear(), P.t.face.clear(), P.t.mesh.triangles.clear();
      continue;
    }
    if (ob.displace && !ob.bump)
      throw ArgumentError("render: object " + std::to_string(oi) + " is displaced but has no bump");
    const TriangleMesh* mesh = ob.surface.mesh.get();
    if (mesh && ob.resolution == 1 && ob.surface.faces.size() == mesh->triangles.size()) {
      // A mesh as it is: its vertices once each (a face-by-face tessellation has three per
      // triangle), each named by the first corner that uses it.
      P.direct = true;
      P.t.mesh.triangles = mesh->triangles;  // into the reused buffers
      P.t.face.assign(mesh->positions.size(), 0);
      P.t.parameter.assign(mesh->positions.size(), Vec2::Zero());
      if (ob.displace)  // where each vertex is displaced (undisplaced ones are the mesh's)
        for (std::size_t f = mesh->triangles.size(); f-- > 0;)  // backwards: the first corner wins
          for (int k = 2; k >= 0; --k) {
            const std::size_t v =
                static_cast<std::size_t>(mesh->triangles[f][static_cast<std::size_t>(k)]);
            P.t.face[v] = static_cast<int>(f);
            P.t.parameter[v] = Vec2(k == 1, k == 2);
          }
    } else {
      TessellateOptions to;
      to.resolution = ob.resolution;
      to.resolution_v = ob.resolution_v;
      to.threads = threads_;
      tessellate_grid(ob.surface, to, P.t);  // into the reused buffers
    }
    P.domains.resize(ob.surface.faces.size());
    for (std::size_t f = 0; f < P.domains.size(); ++f)
      P.domains[f] = ob.surface.face_domain(static_cast<int>(f));
    P.mv = pass_.view * ob.model;
    P.mvp = pass_.projection * P.mv;
    P.normal_matrix = P.mv.block<3, 3>(0, 0).inverse().transpose();
    P.translucent = ob.material.translucent();
  }
  // Vertex positions (undisplaced or displaced) in fixed blocks, in parallel.
  struct Block {
    int object;
    std::size_t first, count;
  };
  std::vector<Block> blocks;
  for (std::size_t oi = 0; oi < objects_.size(); ++oi) {
    const std::size_t n = objects_[oi].vertex_count();
    resize_populated(objects_[oi].t.mesh.positions, n);
    resize_populated(objects_[oi].win, n);
    resize_populated(objects_[oi].inside, n);
    for (std::size_t s = 0; s < n; s += kVertexBlock)
      blocks.push_back({static_cast<int>(oi), s, std::min(kVertexBlock, n - s)});
  }
  const DisplacementPtr& flat = flat_displacement();
  detail::parallel_for(static_cast<int>(blocks.size()), threads_, [&](int b) {
    const Block& B = blocks[static_cast<std::size_t>(b)];
    Prepared& P = objects_[static_cast<std::size_t>(B.object)];
    const std::span<Vec3> pos(P.t.mesh.positions.data() + B.first, B.count);
    if (P.direct && !P.ob->displace) {  // the mesh's own positions, not re-interpolated
      std::copy_n(P.ob->surface.mesh->positions.begin() + static_cast<std::ptrdiff_t>(B.first),
                  B.count, pos.begin());
    } else {
      std::vector<double> u(B.count), v(B.count);
      for (std::size_t k = 0; k < B.count; ++k)
        u[k] = P.t.parameter[B.first + k].x(), v[k] = P.t.parameter[B.first + k].y();
      const std::span<const int> faces(P.t.face.data() + B.first, B.count);
      if (P.ob->displace)
        displace_batch(P.ob->surface, P.ob->bump, faces, u, v, NormalMethod::exact, pos, {});
      else
        displace_batch(P.ob->surface, flat, faces, u, v, NormalMethod::none, pos, {});
    }
    for (std::size_t k = 0; k < B.count; ++k) {
      const Vec4 c = P.mvp * pos[k].homogeneous();
      const bool in = c.allFinite() && raster::inside_frustum(c) &&
                      (!pass_.clip_plane || pass_.clip_plane->dot(c) >= 0);
      P.inside[B.first + k] = in;
      if (in) P.win[B.first + k] = raster::to_window(c, st_.width, st_.height);
    }
  });
  for (std::size_t oi = 0; oi < objects_.size(); ++oi) {
    Prepared& P = objects_[oi];
    if (P.vertex_count() == 0) continue;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Vec3& p : P.t.mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    P.sort_key = (P.mv * (0.5 * (lo + hi)).homogeneous()).z();
    P.world_lo = Vec3::Constant(std::numeric_limits<double>::infinity()), P.world_hi = -P.world_lo;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                        (c & 4) ? hi.z() : lo.z());
      const Vec3 w = (P.ob->model * corner.homogeneous()).head<3>();
      P.world_lo = P.world_lo.cwiseMin(w), P.world_hi = P.world_hi.cwiseMax(w);
    }
    prepare_environment(oi, lo, hi);
  }
  if (stats_) stats_->tessellate_ms += ms_since(t0) - stats_->passes_ms;
}

}  // namespace wrinkle::detail::pipeline
