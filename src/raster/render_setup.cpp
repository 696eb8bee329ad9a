// Set-up and binning: chunks of kChunkTriangles triangles clipped (raster::clip_triangle), set
// up (snapped edges, top-left biases, depth plane) and binned to kTile × kTile tiles by a
// counting sort, in parallel.
#include <algorithm>
#include <atomic>

#include "../core/detail/memory.hpp"
#include "../core/detail/parallel.hpp"
#include "detail/pipeline.hpp"

namespace wrinkle::detail::pipeline {

void Renderer::setup_chunks() {
  const auto t0 = Clock::now();
  tiles_x_ = (st_.width + kTile - 1) / kTile;
  tiles_y_ = (st_.height + kTile - 1) / kTile;
  const std::size_t tiles = static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>(tiles_y_);
  object_chunks_.assign(objects_.size(), {});
  std::size_t count = 0;
  for (std::size_t oi = 0; oi < objects_.size(); ++oi)
    count += (objects_[oi].t.mesh.triangles.size() + kChunkTriangles - 1) / kChunkTriangles;
  chunks_.resize(count);  // reused chunks keep their buffers' capacity
  std::size_t total = 0;
  for (const Prepared& P : objects_) total += P.t.mesh.triangles.size();
  // A thread leaves a block when fewer than a chunk's triangles are left in it, so it packs at
  // least 3/4 of every block it leaves: 4/3 the triangles and a block per thread always fit
  // (past them a chunk's triangles go to a vector of their own).
  TriArena& arena = tri_arena_;
  const std::size_t block = std::min(TriArena::kTriBlock, std::max<std::size_t>(total, 1));
  const std::size_t slots = std::max<std::size_t>(1, static_cast<std::size_t>(threads_));
  const std::size_t need = total + total / 3 + slots * block;
  if (arena.capacity < need) {
    arena.data = std::make_unique_for_overwrite<Tri[]>(need);  // not zeroed: pages made as used
    arena.capacity = need;
  }
  arena.next = 0;
  arena.blocks.assign(slots, {});
  std::size_t next = 0;
  for (std::size_t oi = 0; oi < objects_.size(); ++oi) {
    const int n = static_cast<int>(objects_[oi].t.mesh.triangles.size());
    for (int s = 0; s < n; s += kChunkTriangles) {
      Chunk& c = chunks_[next];
      c.object = static_cast<int>(oi), c.first = s, c.count = std::min(kChunkTriangles, n - s);
      c.clip_bary.clear();
      object_chunks_[oi].push_back(static_cast<int>(next++));
    }
  }
  const bool cull = st_.cull_back;
  const bool flip = pass_.flip_winding;
  const Vec4* user_plane = pass_.clip_plane ? &*pass_.clip_plane : nullptr;
  const int W = st_.width, H = st_.height;
  const bool multisample = st_.samples > 1;
  detail::parallel_for(static_cast<int>(chunks_.size()), threads_, [&](int ci) {
    Chunk& c = chunks_[static_cast<std::size_t>(ci)];
    const Prepared& P = objects_[static_cast<std::size_t>(c.object)];
    // This thread's block (a loop run serially, even inside another team, uses one of them).
    TriArena::Block& mine = arena.blocks[std::min(static_cast<std::size_t>(omp_get_thread_num()),
                                                  arena.blocks.size() - 1)];
    const auto own = static_cast<std::size_t>(c.count);
    if (mine.end - mine.at < own) {
      const std::size_t want = std::max(block, own);
      const std::size_t at = std::atomic_ref<std::size_t>(arena.next).fetch_add(want);
      mine = at + want <= arena.capacity ? TriArena::Block{at, at + want} : TriArena::Block{};
    }
    c.tris.reset(arena.data.get() + mine.at, mine.end - mine.at);
    const auto add = [&](const raster::WinVertex(&w)[3], int triangle, int clip) {
      Tri& t = c.tris.next();  // set up in place; kept only at commit()
      // A mirrored pass culls the other winding: set up the triangle with its vertices swapped
      // (the weights follow the slots, so the mapping back to the triangle stays right).
      if (!raster::setup(w, cull && !flip, W, H, t.s, multisample)) return;
      if (cull && flip && t.s.front) return;
      const auto& tv = P.t.mesh.triangles[static_cast<std::size_t>(triangle)];
      t.vertex[0] = tv[0], t.vertex[1] = tv[1], t.vertex[2] = tv[2];
      t.face = P.direct ? -1 : P.t.face[static_cast<std::size_t>(tv[0])];
      t.object = c.object, t.triangle = triangle, t.clip = clip;
      c.tris.commit();
    };
    for (int k = 0; k < c.count; ++k) {
      const int ti = c.first + k;
      const auto& tri = P.t.mesh.triangles[static_cast<std::size_t>(ti)];
      const std::size_t a = static_cast<std::size_t>(tri[0]), b = static_cast<std::size_t>(tri[1]),
                        d = static_cast<std::size_t>(tri[2]);
      if (P.inside[a] && P.inside[b] && P.inside[d]) {
        const raster::WinVertex w[3] = {P.win[a], P.win[b], P.win[d]};
        add(w, ti, -1);
        continue;
      }
      const Vec4 clip[3] = {P.mvp * P.t.mesh.positions[a].homogeneous(),
                            P.mvp * P.t.mesh.positions[b].homogeneous(),
                            P.mvp * P.t.mesh.positions[d].homogeneous()};  // as in prepare()
      raster::ClipVertex poly[raster::kMaxClipped];
      const int n = raster::clip_triangle(clip, poly, user_plane);
      raster::WinVertex win[raster::kMaxClipped];
      for (int i = 0; i < n; ++i) win[i] = raster::to_window(poly[i].p, W, H);
      for (int i = 1; i + 1 < n; ++i) {
        const raster::WinVertex w[3] = {win[0], win[i], win[i + 1]};
        c.clip_bary.push_back({poly[0].bary, poly[i].bary, poly[i + 1].bary});
        add(w, ti, static_cast<int>(c.clip_bary.size()) - 1);
      }
    }
    // Bin by tile (counting sort: tiles in order, triangles in order within each).
    c.bin_offset.assign(tiles + 1, 0);
    for (const Tri& t : c.tris)
      for (int ty = t.s.y0 / kTile; ty <= t.s.y1 / kTile; ++ty)
        for (int tx = t.s.x0 / kTile; tx <= t.s.x1 / kTile; ++tx)
          ++c.bin_offset[static_cast<std::size_t>(ty * tiles_x_ + tx) + 1];
    for (std::size_t i = 1; i <= tiles; ++i) c.bin_offset[i] += c.bin_offset[i - 1];
    c.bin_items.resize(c.bin_offset[tiles]);
    std::vector<std::uint32_t> fill(c.bin_offset.begin(), c.bin_offset.end() - 1);
    for (std::size_t i = 0; i < c.tris.size(); ++i) {
      const Tri& t = c.tris[i];
      for (int ty = t.s.y0 / kTile; ty <= t.s.y1 / kTile; ++ty)
        for (int tx = t.s.x0 / kTile; tx <= t.s.x1 / kTile; ++tx)
          c.bin_items[fill[static_cast<std::size_t>(ty * tiles_x_ + tx)]++] =
              static_cast<std::uint32_t>(i);
    }
    mine.at += c.tris.in_slice();
  });
  if (stats_) {
    stats_->geometry_ms += ms_since(t0);
    for (const Chunk& c : chunks_) stats_->triangles += static_cast<long long>(c.tris.size());
  }
}

}  // namespace wrinkle::detail::pipeline
