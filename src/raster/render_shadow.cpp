// Shadow maps: for every light with Light::shadow, the depth of the nearest opaque surface as
// the light sees it (a directional light: one orthographic map fitted to the scene's box; a
// point light: six 90° cube faces), rasterized by the same rules as the image (clipping, snapped
// edges, top-left rule, pixel centers), each triangle's depth pushed back by GL's polygon offset
// (factor · max(|dz/dx|, |dz/dy|) + units · 2^-24: the slope-scaled bias). Looked up with
// bilinear percentage-closer filtering (GL's LINEAR depth comparison: four texels compared,
// weighted bilinearly), at the point of the drawn triangle under the pixel, so that the map and
// the receiver are the same surface.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "../core/detail/parallel.hpp"
#include "../core/detail/simd.hpp"
#include "detail/pipeline.hpp"
#include "wrinkle/raster/environment.hpp"

namespace wrinkle::detail::pipeline {

namespace {

constexpr double kOffsetFactor = 1.5;  // texels of slope: bilinear PCF reaches 1 texel
constexpr double kOffsetUnits = 64;    // steps of 2^-24 in depth
constexpr int kBand = kShadowBand;

// The cube face a direction falls on (as cube_face chooses it: x, then y, then z on ties).
inline int major_face(const Vec3& r) {
  const double ax = std::abs(r.x()), ay = std::abs(r.y()), az = std::abs(r.z());
  if (ax >= ay && ax >= az) return r.x() >= 0 ? 0 : 1;
  if (ay >= az) return r.y() >= 0 ? 2 : 3;
  return r.z() >= 0 ? 4 : 5;
}

constexpr std::uint32_t kClipped = 0x80000000u;  // a bin entry naming a clipped triangle
constexpr std::uint8_t kMixed = 6;               // a triangle over more than one cube face

struct Piece {
  std::size_t object;
  int first, count;
};

}  // namespace

struct ShadowScratch {
  std::vector<Piece> pieces, vertex_pieces;
  std::vector<std::vector<Vec4>> clip;              // per object, per vertex
  std::vector<std::vector<raster::WinVertex>> win;  // the same in the map's pixels, where
  std::vector<std::vector<unsigned char>> inside;   // the vertex is inside the view volume
  // Per piece: the window triangles its clipped triangles leave, and per band the triangles
  // that may cover its rows (k: triangle first + k of the piece; kClipped | j: clipped[j]).
  std::vector<std::vector<std::array<raster::WinVertex, 3>>> clipped;
  std::vector<std::vector<std::vector<std::uint32_t>>> bins;
  // A point light's: per object the cube face of each vertex and of each triangle (kMixed
  // where its vertices' faces differ), once for the six faces.
  std::vector<std::vector<std::uint8_t>> vertex_face, triangle_face;
};

namespace {

// Eight and four lanes of doubles, floats and integers (GCC vector extensions: each clone of
// WRINKLE_CLONES lowers them to its own registers: eight doubles are one zmm, two ymm or four
// xmm). The helpers that take or return them are inlined internal functions, so no ABI carries
// them: GCC's note that such an ABI depends on the instruction set (-Wpsabi) does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
using V8d = double __attribute__((vector_size(64)));
using V8l = std::int64_t __attribute__((vector_size(64)));
using V8f = float __attribute__((vector_size(32)));
using V8u = std::uint32_t __attribute__((vector_size(32)));
using V4d = double __attribute__((vector_size(32)));
using V4f = float __attribute__((vector_size(16)));
using V4i = std::int32_t __attribute__((vector_size(16)));

// Conversions of a scalar or of four lanes: to T (truncating towards zero to an integer type,
// as static_cast does), and to float. Every helper of lanes is inlined, always: one left out of
// line would be compiled for baseline x86-64 and called by a clone with another ABI.
template <class T, class U>
[[gnu::always_inline]] inline T convert(U u) {
  if constexpr (std::is_arithmetic_v<U>)
    return static_cast<T>(u);
  else
    return __builtin_convertvector(u, T);
}
[[gnu::always_inline]] inline float convert_float(double z) { return static_cast<float>(z); }
[[gnu::always_inline]] inline V4f convert_float(V4d z) { return __builtin_convertvector(z, V4f); }
// Element i of p as a double, of a scalar index or of four.
template <class E>
[[gnu::always_inline]] inline void gather(const E* p, int i, double& v) {
  v = static_cast<double>(p[i]);
}
template <class E>
[[gnu::always_inline]] inline void gather(const E* p, const V4i& i, V4d& v) {
  for (int l = 0; l < 4; ++l) v[l] = static_cast<double>(p[i[l]]);
}
template <class I>
[[gnu::always_inline]] inline I clamp_index(I i, int size) {
  i = i < 0 ? 0 : i;
  return i > size - 1 ? size - 1 : i;
}

}  // namespace

// Draws triangle d into rows [ry0, ry1] of the size × size depth map: at each covered texel
// center, depth ← min(depth, z_w + offset) as float. Covered as raster::scan covers it (the
// three 64-bit edge functions, less their top-left biases, ≥ 0); z_w is raster::depth_at there,
// (z0 + dzdx ((x + 0.5) − wx0)) + dzdy ((y + 0.5) − wy0), clamped to [0, 1] (min(max(·, 0), 1) is
// std::clamp for every value). Eight texels of a row at a time, without a branch on coverage: a
// texel is covered where the OR of its edge functions has no sign bit (a center right of the box
// is outside the snapped triangle, so no lane needs a test against x1). The lanes not covered
// are stored unchanged (the band's rows belong to this thread); past the map's last column, the
// texels are drawn one by one. (No vector comparison feeds a mask: GCC 12 splits those into one
// scalar compare per lane.)
WRINKLE_CLONES void draw_depth(const DepthTri& d, int ry0, int ry1, int size, float* depth) {
  const raster::Setup& t = d.s;
  const int x0 = t.x0, x1 = t.x1, y0 = std::max(t.y0, ry0), y1 = std::min(t.y1, ry1);
  if (y0 > y1) return;
  const double z0 = t.z0, dzdx = t.dzdx, dzdy = t.dzdy, wx0 = t.wx[0], wy0 = t.wy[0],
               offset = d.offset;
  std::int64_t dx[3], dy[3], row[3];
  raster::edge_functions(t, static_cast<std::int64_t>(x0) * raster::kSub + raster::kSub / 2,
                         static_cast<std::int64_t>(y0) * raster::kSub + raster::kSub / 2, dx, dy,
                         row);
  for (int i = 0; i < 3; ++i) dx[i] *= raster::kSub, dy[i] *= raster::kSub;  // one texel
  const V8l lane = {0, 1, 2, 3, 4, 5, 6, 7};
  const V8d lane_d = {0, 1, 2, 3, 4, 5, 6, 7};
  const V8l sx0 = lane * dx[0], sx1 = lane * dx[1], sx2 = lane * dx[2];
  const int vector_end = size - 8;  // the last column a vector may start at
  for (int y = y0; y <= y1; ++y) {
    float* __restrict r = depth + static_cast<std::size_t>(y) * static_cast<std::size_t>(size);
    const double zy = dzdy * ((y + 0.5) - wy0);
    std::int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    int x = x0;
    for (; x <= x1 && x <= vector_end; x += 8) {
      const V8l out = (e0 + sx0) | (e1 + sx1) | (e2 + sx2);
      const V8u keep = __builtin_convertvector(out >> 63, V8u);  // all ones: not covered
      const V8d xs = static_cast<double>(x) + lane_d;
      V8d z = z0 + dzdx * ((xs + 0.5) - wx0) + zy;
      z = z < 0.0 ? 0.0 : z;  // std::max(z, 0.0)
      z = 1.0 < z ? 1.0 : z;  // std::min(z, 1.0)
      const V8f zf = __builtin_convertvector(z + offset, V8f);
      V8f cur;
      std::memcpy(&cur, r + x, sizeof cur);
      const V8f low = zf < cur ? zf : cur;                      // std::min(cur, zf)
      const V8u bits = ((V8u)low & ~keep) | ((V8u)cur & keep);  // vector casts: the bits
      std::memcpy(r + x, &bits, sizeof bits);
      e0 += 8 * dx[0], e1 += 8 * dx[1], e2 += 8 * dx[2];
    }
    for (; x <= x1; ++x, e0 += dx[0], e1 += dx[1], e2 += dx[2])
      if ((e0 | e1 | e2) >= 0)
        r[x] = std::min(
            r[x], static_cast<float>(raster::depth_at(z0, dzdx, dzdy, wx0, wy0, x + 0.5, y + 0.5) +
                                     offset));
    row[0] += dy[0], row[1] += dy[1], row[2] += dy[2];
  }
}

namespace {

// Rasterizes the opaque objects' triangles seen through `to_clip` (world → clip) into a
// size × size depth map: vertices transformed once, triangles wholly outside one clip plane
// rejected before clipping, the rest binned to bands of rows in parallel pieces, the bands set
// up, filled and drawn in parallel. A cube face (cube: the scratch's vertex and triangle faces
// are set) transforms only its own vertices and skips the triangles of the other faces; a
// triangle over several faces has its three vertices transformed where it is binned.
void rasterize_depth(const std::vector<Prepared>& objects, int exclude, const Mat4& to_clip,
                     int size, int threads, std::vector<float>& depth,
                     std::vector<std::int32_t>& used, bool cube, int face, bool cull, bool mirrored,
                     ShadowScratch& scratch) {
  // The scratch's vectors keep their capacity from call to call (cleared, never freed).
  std::vector<Piece>&pieces = scratch.pieces, &vertex_pieces = scratch.vertex_pieces;
  pieces.clear(), vertex_pieces.clear();
  std::vector<std::vector<Vec4>>& clip = scratch.clip;
  std::vector<std::vector<raster::WinVertex>>& win = scratch.win;
  std::vector<std::vector<unsigned char>>& inside = scratch.inside;
  clip.resize(objects.size()), win.resize(objects.size()), inside.resize(objects.size());
  for (std::size_t oi = 0; oi < objects.size(); ++oi) {
    if (objects[oi].translucent || static_cast<int>(oi) == exclude) continue;
    const int n = static_cast<int>(objects[oi].t.mesh.triangles.size());
    for (int s = 0; s < n; s += kChunkTriangles)
      pieces.push_back({oi, s, std::min(kChunkTriangles, n - s)});
    const int nv = static_cast<int>(objects[oi].vertex_count());
    clip[oi].resize(static_cast<std::size_t>(nv));
    win[oi].resize(static_cast<std::size_t>(nv)), inside[oi].resize(static_cast<std::size_t>(nv));
    for (int s = 0; s < nv; s += static_cast<int>(kVertexBlock))
      vertex_pieces.push_back({oi, s, std::min(static_cast<int>(kVertexBlock), nv - s)});
  }
  detail::parallel_for(static_cast<int>(vertex_pieces.size()), threads, [&](int pi) {
    const Piece& pc = vertex_pieces[static_cast<std::size_t>(pi)];
    const Prepared& P = objects[pc.object];
    const Mat4 m = to_clip * P.ob->model;
    const std::uint8_t* vf = cube ? scratch.vertex_face[pc.object].data() : nullptr;
    for (int k = pc.first; k < pc.first + pc.count; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (vf && vf[i] != face) continue;  // read only by triangles binned as kMixed
      const Vec4 c = m * P.t.mesh.positions[i].homogeneous();
      clip[pc.object][i] = c;
      // The window position once per vertex, not once per triangle corner (three divisions a
      // triangle), for the triangles that need no clipping.
      inside[pc.object][i] = raster::inside_frustum(c);
      if (inside[pc.object][i]) win[pc.object][i] = raster::to_window(c, size, size);
    }
  });
  const int bands = (size + kBand - 1) / kBand;
  std::vector<std::vector<std::array<raster::WinVertex, 3>>>& clipped = scratch.clipped;
  std::vector<std::vector<std::vector<std::uint32_t>>>& bins = scratch.bins;
  if (bins.size() < pieces.size()) clipped.resize(pieces.size()), bins.resize(pieces.size());
  // The bands a window triangle may cover: from its unsnapped rows, one row of margin (snapping
  // moves a vertex by at most 1/512). The set-up triangle's own rows decide what is drawn.
  const auto band_range = [&](const raster::WinVertex& p, const raster::WinVertex& q,
                              const raster::WinVertex& r, int& lo, int& hi) {
    const double y_lo = std::min({p.y, q.y, r.y}) - 1, y_hi = std::max({p.y, q.y, r.y}) + 1;
    lo = y_lo <= 0 ? 0 : std::min(bands - 1, static_cast<int>(std::min(y_lo, 1e9)) / kBand);
    hi = y_hi <= 0 ? -1 : std::min(bands - 1, static_cast<int>(std::min(y_hi, 1e9)) / kBand);
  };
  detail::parallel_for(static_cast<int>(pieces.size()), threads, [&](int pi) {
    const Piece& pc = pieces[static_cast<std::size_t>(pi)];
    const Prepared& P = objects[pc.object];
    std::vector<std::array<raster::WinVertex, 3>>& cl = clipped[static_cast<std::size_t>(pi)];
    std::vector<std::vector<std::uint32_t>>& bin = bins[static_cast<std::size_t>(pi)];
    cl.clear();
    bin.resize(static_cast<std::size_t>(bands));
    for (auto& b : bin) b.clear();
    const std::vector<unsigned char>& in = inside[pc.object];
    const std::vector<raster::WinVertex>& wv = win[pc.object];
    const std::vector<Vec4>& cv = clip[pc.object];
    const std::uint8_t* tf = cube ? scratch.triangle_face[pc.object].data() + pc.first : nullptr;
    const Mat4 m = to_clip * P.ob->model;  // as the vertex pass multiplies, bit for bit
    for (int k = 0; k < pc.count; ++k) {
      // A cube face: a triangle wholly inside another face's frustum is not here.
      if (tf && tf[k] != face && tf[k] != kMixed) continue;
      const auto& t = P.t.mesh.triangles[static_cast<std::size_t>(pc.first + k)];
      const auto a = static_cast<std::size_t>(t[0]), b = static_cast<std::size_t>(t[1]),
                 e = static_cast<std::size_t>(t[2]);
      int lo, hi;
      const bool mixed = tf && tf[k] == kMixed;
      if (!mixed && in[a] && in[b] && in[e]) {  // as to_window of the clip points below
        band_range(wv[a], wv[b], wv[e], lo, hi);
        for (int band = lo; band <= hi; ++band)
          bin[static_cast<std::size_t>(band)].push_back(static_cast<std::uint32_t>(k));
        continue;
      }
      const Vec4 c[3] = {mixed ? Vec4(m * P.t.mesh.positions[a].homogeneous()) : cv[a],
                         mixed ? Vec4(m * P.t.mesh.positions[b].homogeneous()) : cv[b],
                         mixed ? Vec4(m * P.t.mesh.positions[e].homogeneous()) : cv[e]};
      // Wholly outside one of the six planes: nothing to draw.
      bool out_all = false;
      for (int axis = 0; axis < 3 && !out_all; ++axis)
        out_all = (c[0][axis] > c[0].w() && c[1][axis] > c[1].w() && c[2][axis] > c[2].w()) ||
                  (c[0][axis] < -c[0].w() && c[1][axis] < -c[1].w() && c[2][axis] < -c[2].w());
      if (out_all) continue;
      raster::ClipVertex poly[raster::kMaxClipped];
      const int n = raster::clip_triangle(c, poly, nullptr);
      raster::WinVertex pw[raster::kMaxClipped];
      for (int i = 0; i < n; ++i) pw[i] = raster::to_window(poly[i].p, size, size);
      for (int i = 1; i + 1 < n; ++i) {
        band_range(pw[0], pw[i], pw[i + 1], lo, hi);
        for (int band = lo; band <= hi; ++band)
          bin[static_cast<std::size_t>(band)].push_back(kClipped |
                                                        static_cast<std::uint32_t>(cl.size()));
        cl.push_back({pw[0], pw[i], pw[i + 1]});
      }
    }
  });
  depth.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(size));
  used.assign(static_cast<std::size_t>(bands), 0);
  // Each band sets up the triangles binned to it and draws their rows inside it: the set-up
  // triangle stays in L1 between the two (a triangle over two bands is set up twice). Depths
  // are minima, so the order of the triangles does not change the map.
  detail::parallel_for(bands, threads, [&](int band) {
    const int y0 = band * kBand, y1 = std::min(size, y0 + kBand) - 1;
    bool any = false;
    for (std::size_t pi = 0; pi < pieces.size() && !any; ++pi)
      any = !bins[pi][static_cast<std::size_t>(band)].empty();
    if (!any) return;  // an empty band is not even filled: the lookup reads it as far
    used[static_cast<std::size_t>(band)] = 1;
    std::fill(depth.begin() + static_cast<std::ptrdiff_t>(y0) * size,
              depth.begin() + static_cast<std::ptrdiff_t>(y1 + 1) * size,
              std::numeric_limits<float>::infinity());
    const auto draw = [&](const raster::WinVertex(&w)[3]) {
      DepthTri d;
      // Culling as the image culls: the faces turned away from the light are not drawn (a
      // mirrored view, as a cube face may be, turns the winding).
      if (!raster::setup(w, cull && !mirrored, size, size, d.s)) return;
      if (cull && mirrored && d.s.front) return;
      d.offset =
          kOffsetFactor * std::max(std::abs(d.s.dzdx), std::abs(d.s.dzdy)) + kOffsetUnits * 0x1p-24;
      draw_depth(d, y0, y1, size, depth.data());
    };
    for (std::size_t pi = 0; pi < pieces.size(); ++pi) {
      const Piece& pc = pieces[pi];
      const Prepared& P = objects[pc.object];
      const std::vector<raster::WinVertex>& wv = win[pc.object];
      for (std::uint32_t k : bins[pi][static_cast<std::size_t>(band)]) {
        if (k & kClipped) {
          const auto& c = clipped[pi][k & ~kClipped];
          const raster::WinVertex w[3] = {c[0], c[1], c[2]};
          draw(w);
          continue;
        }
        const auto& t = P.t.mesh.triangles[static_cast<std::size_t>(pc.first) + k];
        const raster::WinVertex w[3] = {wv[static_cast<std::size_t>(t[0])],
                                        wv[static_cast<std::size_t>(t[1])],
                                        wv[static_cast<std::size_t>(t[2])]};
        draw(w);
      }
    }
  });
}

// The views of a cube shadow map's faces, as capture_faces orients them.
Mat4 cube_face_view(int f, const Vec3& center) {
  const Vec3 F = cube_direction(f, 0.5, 0.5), R = cube_direction(f, 1, 0.5) - F,
             U = cube_direction(f, 0.5, 1) - F;
  Mat4 v = Mat4::Identity();
  v.block<1, 3>(0, 0) = R.transpose(), v.block<1, 3>(1, 0) = U.transpose(),
                   v.block<1, 3>(2, 0) = -F.transpose();
  return v * translate(-center);
}

}  // namespace

void Renderer::build_shadows() {
  const auto t0 = Clock::now();
  shadows_.assign(pass_.lights.size(), nullptr);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<std::pair<Vec3, Vec3>> boxes;
  for (std::size_t oi = 0; oi < objects_.size(); ++oi) {
    const Prepared& P = objects_[oi];
    if (P.translucent || P.vertex_count() == 0 || static_cast<int>(oi) == pass_.exclude) continue;
    lo = lo.cwiseMin(P.world_lo), hi = hi.cwiseMax(P.world_hi);
    boxes.emplace_back(P.world_lo, P.world_hi);
  }
  if (boxes.empty()) return;
  for (std::size_t li = 0; li < pass_.lights.size(); ++li) {
    const WorldLight& l = pass_.lights[li];
    if (!l.shadow) continue;
    // The store's map for this light, reused (its pages stay mapped from frame to frame).
    if (shadow_store_.size() <= li) shadow_store_.resize(li + 1);
    if (!shadow_store_[li]) shadow_store_[li] = std::make_shared<ShadowMap>();
    std::shared_ptr<ShadowMap> map = shadow_store_[li];
    if (!map->scratch) map->scratch = std::make_shared<ShadowScratch>();
    map->size = l.shadow_map_size;
    if (l.directional) {
      // Looking along −d at the box's center; the orthographic box fits the scene's box.
      const Vec3 d = l.position.normalized(), c = 0.5 * (lo + hi);
      const Vec3 up = std::abs(d.z()) < 0.9 ? Vec3(0, 0, 1) : Vec3(1, 0, 0);
      const double r = std::max(0.5 * (hi - lo).norm(), 1e-9);
      const Mat4 view = look_at(c + 2 * r * d, c, up);
      Vec3 a = Vec3::Constant(std::numeric_limits<double>::infinity()), b = -a;
      for (int k = 0; k < 8; ++k) {
        const Vec3 corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                          (k & 4) ? hi.z() : lo.z());
        const Vec3 e = (view * corner.homogeneous()).head<3>();
        a = a.cwiseMin(e), b = b.cwiseMax(e);
      }
      // One texel of margin around the box; the depth range a little wider than the box.
      const Vec3 pad = (b - a).cwiseMax(1e-9) * (1.0 / map->size) + Vec3::Constant(1e-9);
      a -= pad, b += pad;
      Mat4 ortho = Mat4::Identity();  // glOrtho(a.x, b.x, a.y, b.y, −b.z, −a.z)
      ortho(0, 0) = 2 / (b.x() - a.x()), ortho(0, 3) = -(b.x() + a.x()) / (b.x() - a.x());
      ortho(1, 1) = 2 / (b.y() - a.y()), ortho(1, 3) = -(b.y() + a.y()) / (b.y() - a.y());
      ortho(2, 2) = -2 / (b.z() - a.z()), ortho(2, 3) = (b.z() + a.z()) / (b.z() - a.z());
      map->faces = 1;
      map->to_clip[0] = ortho * view;
    } else {
      auto [near, far] = capture_clip_range(l.position, boxes);
      map->faces = 6;
      for (int f = 0; f < 6; ++f)
        map->to_clip[static_cast<std::size_t>(f)] =
            perspective(90, 1, near, far) * cube_face_view(f, l.position);
    }
    if (!l.directional) {  // each vertex's and triangle's cube face, once for the six
      ShadowScratch& sc = *map->scratch;
      sc.vertex_face.resize(objects_.size()), sc.triangle_face.resize(objects_.size());
      for (std::size_t oi = 0; oi < objects_.size(); ++oi) {
        const Prepared& P = objects_[oi];
        std::vector<std::uint8_t>&vf = sc.vertex_face[oi], &tf = sc.triangle_face[oi];
        vf.resize(P.vertex_count()), tf.resize(P.t.mesh.triangles.size());
        const int nv = static_cast<int>(vf.size()), nt = static_cast<int>(tf.size());
        const int block = static_cast<int>(kVertexBlock);
        detail::parallel_for((nv + block - 1) / block, threads_, [&](int b) {
          for (int k = b * block; k < std::min(nv, (b + 1) * block); ++k)
            vf[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(major_face(
                (P.ob->model * P.t.mesh.positions[static_cast<std::size_t>(k)].homogeneous())
                    .head<3>() -
                l.position));
        });
        detail::parallel_for((nt + kChunkTriangles - 1) / kChunkTriangles, threads_, [&](int b) {
          for (int k = b * kChunkTriangles; k < std::min(nt, (b + 1) * kChunkTriangles); ++k) {
            const auto& t = P.t.mesh.triangles[static_cast<std::size_t>(k)];
            const std::uint8_t f0 = vf[static_cast<std::size_t>(t[0])];
            tf[static_cast<std::size_t>(k)] =
                f0 == vf[static_cast<std::size_t>(t[1])] && f0 == vf[static_cast<std::size_t>(t[2])]
                    ? f0
                    : kMixed;
          }
        });
      }
    }
    for (int f = 0; f < map->faces; ++f)
      rasterize_depth(
          objects_, pass_.exclude, map->to_clip[static_cast<std::size_t>(f)], map->size, threads_,
          map->depth[static_cast<std::size_t>(f)], map->used[static_cast<std::size_t>(f)],
          !l.directional, f, st_.cull_back,
          !l.directional && cube_face_view(f, l.position).block<3, 3>(0, 0).determinant() < 0,
          *map->scratch);
    shadows_[li] = map;
  }
  if (stats_) stats_->shadows_ms += ms_since(t0);
}

namespace {

// World points (SoA) of object points (AoS) through the affine rows of `model` (row-major 3 × 4),
// rounded as Eigen's (model · p̃).head<3>() rounds them: ((m0 x + m1 y) + m2 z) + m3.
WRINKLE_CLONES void to_world_kernel(const double* __restrict m, const double* __restrict p,
                                    std::size_t n, double* __restrict wx, double* __restrict wy,
                                    double* __restrict wz) {
  for (std::size_t k = 0; k < n; ++k) {
    const double x = p[3 * k], y = p[3 * k + 1], z = p[3 * k + 2];
    wx[k] = ((m[0] * x + m[1] * y) + m[2] * z) + m[3];
    wy[k] = ((m[4] * x + m[5] * y) + m[6] * z) + m[7];
    wz[k] = ((m[8] * x + m[9] * y) + m[10] * z) + m[11];
  }
}

// Texel coordinates (x, y) and depth z of world points through clip matrix m (row-major 4 × 4); ok[k] is 0 where the point is behind the light's eye or its
// texel coordinates are out of all range (lit).
WRINKLE_CLONES void project_kernel(const double* __restrict m, double size,
                                   const double* __restrict wx, const double* __restrict wy,
                                   const double* __restrict wz, std::size_t n,
                                   double* __restrict tx, double* __restrict ty,
                                   double* __restrict tz, unsigned char* __restrict ok) {
  for (std::size_t k = 0; k < n; ++k) {
    const double x = wx[k], y = wy[k], z = wz[k];
    const double cw = ((m[12] * x + m[13] * y) + m[14] * z) + m[15];
    const double iw = 1 / (cw > 0 ? cw : 1.0);
    const double X = ((((m[0] * x + m[1] * y) + m[2] * z) + m[3]) * iw + 1) * 0.5 * size - 0.5;
    const double Y = ((((m[4] * x + m[5] * y) + m[6] * z) + m[7]) * iw + 1) * 0.5 * size - 0.5;
    const double Z = ((((m[8] * x + m[9] * y) + m[10] * z) + m[11]) * iw + 1) * 0.5;
    const double ax = X < 0 ? -X : X, ay = Y < 0 ? -Y : Y;
    ok[k] = cw > 0 && ax < 1e9 && ay < 1e9;
    tx[k] = ok[k] ? X : 0.0, ty[k] = ok[k] ? Y : 0.0, tz[k] = Z;
  }
}

// The lit fraction at texel point (x, y), depth z of a face's map d: bilinear percentage-closer
// filtering (GL's LINEAR depth comparison), the four nearest texels compared and their results
// weighted bilinearly; the rows of a band nothing was drawn in (used[band] = 0) count as lit
// without being read. T is double or V4d (four points; their comparisons are selects, never
// branches), I int or V4i.
template <class T, class I>
[[gnu::always_inline]] inline T pcf(T x, T y, T z, int size, const float* d,
                                    const std::int32_t* used) {
  // Floors by truncation and a select (std::floor is a library call on baseline x86-64).
  T fx = convert<T>(convert<I>(x)), fy = convert<T>(convert<I>(y));
  fx = fx > x ? fx - 1.0 : fx;
  fy = fy > y ? fy - 1.0 : fy;
  const T ax = x - fx, ay = y - fy;
  const I ix = convert<I>(fx), iy = convert<I>(fy);
  const I x0 = clamp_index(ix, size), x1 = clamp_index(ix + 1, size);
  const I y0 = clamp_index(iy, size), y1 = clamp_index(iy + 1, size);
  const T zf = convert<T>(convert_float(z));  // the float depth, compared in double (exactly)
  const T wx0 = 1 - ax, wx1 = ax, wy0 = 1 - ay, wy1 = ay;
  T d00, d01, d10, d11, u0, u1;
  gather(d, y0 * size + x0, d00), gather(d, y0 * size + x1, d01);
  gather(d, y1 * size + x0, d10), gather(d, y1 * size + x1, d11);
  gather(used, y0 / kBand, u0), gather(used, y1 / kBand, u1);
  const T row0 = (zf <= d00 ? wx0 : 0.0) + (zf <= d01 ? wx1 : 0.0);
  const T row1 = (zf <= d10 ? wx0 : 0.0) + (zf <= d11 ? wx1 : 0.0);
  T lit{};  // +0, as the scalar sum started
  lit += u0 != 0.0 ? wy0 * row0 : wy0;
  lit += u1 != 0.0 ? wy1 * row1 : wy1;
  return lit;
}

}  // namespace

// pcf at the texel points (tx, ty), depths tz of one face, into out[k] where wanted[k] (1 where
// !ok[k]). Four points at a time without a branch, so that the texel loads (misses in a map of
// 16 MB) overlap. (Eight at a time spill on AVX2: the paired shadow frames took 1.49x / 1.47x
// the frame without there, against 1.42x / 1.40x with four; the same with AVX-512.)
WRINKLE_CLONES void pcf_kernel(const float* __restrict d, const std::int32_t* __restrict used,
                               int size, const double* __restrict tx, const double* __restrict ty,
                               const double* __restrict tz, const unsigned char* __restrict ok,
                               const unsigned char* __restrict wanted, std::size_t n,
                               double* __restrict out) {
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    V4d x, y, z, o;
    std::memcpy(&x, tx + k, sizeof x), std::memcpy(&y, ty + k, sizeof y);
    std::memcpy(&z, tz + k, sizeof z), std::memcpy(&o, out + k, sizeof o);
    const V4d lit = pcf<V4d, V4i>(x, y, z, size, d, used);
    V4d okd, wd;
    for (int l = 0; l < 4; ++l) okd[l] = ok[k + l], wd[l] = wanted[k + l];
    const V4d v = okd != 0.0 ? lit : 1.0;
    o = wd != 0.0 ? v : o;
    std::memcpy(out + k, &o, sizeof o);
  }
  for (; k < n; ++k) {
    if (!wanted[k]) continue;
    out[k] = ok[k] ? pcf<double, int>(tx[k], ty[k], tz[k], size, d, used) : 1.0;
  }
}

void ShadowMap::visibility_batch(const Mat4& model, const Vec3* points, const unsigned char* wanted,
                                 std::size_t n, const Vec3& light_position, bool directional,
                                 double* out) const {
  thread_local std::vector<double> w[3], t[3];
  thread_local std::vector<unsigned char> ok, face;
  for (auto* v : {&w[0], &w[1], &w[2], &t[0], &t[1], &t[2]}) v->resize(n);
  ok.resize(n), face.resize(n);
  double a[12], m[6][16];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) a[4 * r + c] = model(r, c);
  for (int f = 0; f < faces; ++f)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m[f][4 * r + c] = to_clip[static_cast<std::size_t>(f)](r, c);
  to_world_kernel(a, points->data(), n, w[0].data(), w[1].data(), w[2].data());
  for (std::size_t k = 0; k < n; ++k)
    face[k] = directional ? 0
                          : static_cast<unsigned char>(
                                major_face(Vec3(w[0][k], w[1][k], w[2][k]) - light_position));
  for (std::size_t s = 0; s < n;) {  // runs of one face: one matrix, vectorized loops
    std::size_t e = s + 1;
    while (e < n && face[e] == face[s]) ++e;
    project_kernel(m[face[s]], size, w[0].data() + s, w[1].data() + s, w[2].data() + s, e - s,
                   t[0].data() + s, t[1].data() + s, t[2].data() + s, ok.data() + s);
    pcf_kernel(depth[face[s]].data(), used[face[s]].data(), size, t[0].data() + s, t[1].data() + s,
               t[2].data() + s, ok.data() + s, wanted + s, e - s, out + s);
    s = e;
  }
}

}  // namespace wrinkle::detail::pipeline
