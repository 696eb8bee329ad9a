// The tiled visibility-buffer renderer (design in include/wrinkle/raster/renderer.hpp).
#include "wrinkle/raster/renderer.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "../core/detail/parallel.hpp"
#include "detail/lighting.hpp"
#include "detail/raster_core.hpp"
#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/bump/tessellate.hpp"
#include "wrinkle/core/limits.hpp"

namespace wrinkle::raster {

namespace {

// d = 0: what objects without a bump (or with bump mapping off) are evaluated with.
const DisplacementPtr& flat_displacement() {
  static const DisplacementPtr flat = std::make_shared<Constant>(0.0);
  return flat;
}

constexpr int kTile = 64;  // tile side in pixels
constexpr int kChunkTriangles =
    8192;  // triangles set up per task (fixed: results do not depend on threads)
constexpr std::size_t kVertexBlock = 4096;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct WorldLight {  // lights in world space: every pass sees them where they are
  Vec3 position;     // or the direction towards a directional light
  Vec3 color;
  bool directional;
};

std::vector<WorldLight> to_world(const std::vector<Light>& lights, const Mat4& view) {
  const Mat4 inv = view.inverse();
  std::vector<WorldLight> out;
  for (const Light& l : lights)
    out.push_back({l.directional ? Vec3(inv.block<3, 3>(0, 0) * l.position)
                                 : Vec3((inv * l.position.homogeneous()).head<3>()),
                   l.color, l.directional});
  return out;
}

// One render pass: a camera plus what the pass leaves out or changes.
struct Pass {
  std::vector<WorldLight> lights;
  Mat4 view, projection;
  bool flip_winding = false;       // a mirrored view: front faces are clockwise
  std::optional<Vec4> clip_plane;  // clip coordinates
  int exclude = -1;                // object left out
  bool reflections = true;         // false inside capture/mirror passes: no recursion
};

// An object ready to rasterize and shade.
struct Prepared {
  const RenderObject* ob = nullptr;
  Tessellation t;
  std::vector<Vec4> clip;  // per vertex
  std::vector<raster::WinVertex> win;
  std::vector<unsigned char> inside;  // per vertex: inside the view volume (no clipping needed)
  Mat4 mv;
  Eigen::Matrix3d normal_matrix;
  Vec3 world_lo, world_hi;  // world-space bounding box of the vertices (empty object: lo > hi)
  bool translucent = false;
  double sort_key = 0;  // eye-space z of the bounding-box center (more negative: farther)
  EnvironmentPtr env;   // what a reflective material sees
  std::shared_ptr<const Image> mirror;  // planar mirror: the reflected render, pixel for pixel
};

struct Tri {
  raster::Setup s;
  int object, triangle, clip;  // clip: index into Chunk::clip_bary, or −1 (the triangle itself)
};

struct Chunk {
  int object = 0, first = 0, count = 0;
  std::vector<Tri> tris;
  std::vector<std::array<Vec3, 3>>
      clip_bary;                          // barycentrics of the original triangle per sub-vertex
  std::vector<std::uint32_t> bin_offset;  // per tile: start in bin_items (size tiles + 1)
  std::vector<std::uint32_t> bin_items;   // indices into tris, grouped by tile, in order
};

struct Framebuffer {
  int W = 0, H = 0;
  RenderTarget target = RenderTarget::rgba8;
  std::vector<std::uint8_t> rgba8;
  std::vector<float> rgbaf;
};

// round(clamp(x, 0, 1) · 255), ties away from zero (as std::lround), without the library call.
std::uint8_t to_unorm8(double x) {
  const double y =
      std::clamp(x, 0.0, 1.0) * 255.0;  // NaN → 0 (clamp keeps it; the test below drops it)
  if (!(y > 0)) return 0;
  const int i = static_cast<int>(y);
  return static_cast<std::uint8_t>(i + (y - i >= 0.5));
}

void store(Framebuffer& fb, std::size_t p, const Eigen::Vector4d& c) {
  if (fb.target == RenderTarget::rgba8)
    for (int k = 0; k < 4; ++k) fb.rgba8[4 * p + static_cast<std::size_t>(k)] = to_unorm8(c[k]);
  else
    for (int k = 0; k < 4; ++k)
      fb.rgbaf[4 * p + static_cast<std::size_t>(k)] = static_cast<float>(c[k]);
}

// A fragment waiting for its shading: pixel and triangle.
struct Frag {
  int x, y;
  const Tri* tri;
  double z;
};

// The big buffers of a render, kept by a RenderCache for the next one.
struct Workspace {
  std::vector<Prepared> objects;
  std::vector<Chunk> chunks;
  Framebuffer fb;
};

class Renderer {
 public:
  Renderer(const World& world, const RenderSettings& st, const Pass& pass, int threads,
           RenderStats* stats, Workspace& ws)
      : world_(world),
        st_(st),
        pass_(pass),
        threads_(threads),
        stats_(stats),
        objects_(ws.objects),
        chunks_(ws.chunks),
        fb_(ws.fb) {}

  /// Renders into the workspace's framebuffer.
  void run();

 private:
  void prepare();
  void setup_chunks();
  void tile(int t, Framebuffer& fb);
  void shade(const Prepared& P, std::span<const Frag> frags,
             std::vector<Eigen::Vector4d>& out) const;
  Eigen::Vector4d background(int x, int y) const;

  const World& world_;
  const RenderSettings& st_;
  Pass pass_;
  int threads_;
  RenderStats* stats_;
  struct EyeLight {
    Vec3 position, color;  // eye space (a direction for directional lights)
    bool directional;
  };
  std::vector<EyeLight> lights_;
  std::vector<Prepared>& objects_;
  std::vector<Chunk>& chunks_;
  Framebuffer& fb_;
  std::vector<int> translucent_order_;  // object indices, in drawing order
  std::vector<std::vector<int>> object_chunks_;
  int tiles_x_ = 0, tiles_y_ = 0;
  Mat4 inv_view_proj_;
  Vec3 eye_world_;
  Eigen::Matrix3d world_to_eye_, eye_to_world_;
};

Image render_pass(const World& world, const RenderSettings& st, const Pass& pass,
                  RenderStats* stats);

// The six faces of a cube map seen from `center` (cube_direction orientation, 90° views).
std::array<Image, 6> capture_faces(const World& world, const std::vector<WorldLight>& lights,
                                   const Vec3& center, int size, const RenderSettings& settings,
                                   int exclude, double near, double far) {
  if (size < 1 || size > 4096)
    throw std::invalid_argument("cube-map capture: size must be 1 … 4096, got " +
                                std::to_string(size));
  if (!center.allFinite())
    throw std::invalid_argument("cube-map capture: the center must be finite");
  RenderSettings sub = settings;
  sub.width = sub.height = size;
  sub.target = RenderTarget::float32;
  sub.progress = nullptr;
  sub.background_environment =
      world.environment !=
      nullptr;  // a reflection sees the sky, whatever the main view's background
  std::array<Image, 6> faces;
  for (int f = 0; f < 6; ++f) {
    const Vec3 F = cube_direction(f, 0.5, 0.5), R = cube_direction(f, 1, 0.5) - F,
               U = cube_direction(f, 0.5, 1) - F;
    Mat4 v = Mat4::Identity();
    v.block<1, 3>(0, 0) = R.transpose(), v.block<1, 3>(1, 0) = U.transpose(),
                     v.block<1, 3>(2, 0) = -F.transpose();
    Pass pass;
    pass.lights = lights;
    pass.view = v * translate(-center);
    pass.projection = perspective(90, 1, near, far);
    pass.exclude = exclude;
    pass.reflections = false;
    faces[static_cast<std::size_t>(f)] = render_pass(world, sub, pass, nullptr);
  }
  return faces;
}

// The world-space plane of a flat object, oriented towards the eye; throws if not flat.
Vec4 mirror_plane(const RenderObject& ob, const Vec3& eye) {
  const Eigen::Matrix3d A = ob.model.block<3, 3>(0, 0);
  const Eigen::Matrix3d Nm = A.inverse().transpose();
  const Domain d0 = ob.surface.face(0).domain();
  const SurfaceFrame f0 = ob.surface.face(0).frame(0.5 * (d0.u0 + d0.u1), 0.5 * (d0.v0 + d0.v1));
  const Vec3 p0 =
      (ob.model *
       ob.surface.face(0).eval(0.5 * (d0.u0 + d0.u1), 0.5 * (d0.v0 + d0.v1)).p.homogeneous())
          .head<3>();
  Vec3 n = (Nm * f0.n).normalized();
  for (int f = 0; f < ob.surface.face_count(); ++f) {
    const Domain d = ob.surface.face(f).domain();
    for (double a : {0.0, 0.5, 1.0})
      for (double b : {0.0, 0.5, 1.0}) {
        const double u = d.u0 + a * d.u_extent(), v = d.v0 + b * d.v_extent();
        const Vec3 p = (ob.model * ob.surface.face(f).eval(u, v).p.homogeneous()).head<3>();
        const Vec3 m = (Nm * ob.surface.face(f).frame(u, v).n).normalized();
        if (std::abs(n.dot(p - p0)) > 1e-9 * (1 + (p - p0).norm()) || (m.cross(n)).norm() > 1e-9)
          throw std::invalid_argument(
              "render: a planar mirror must be flat; this object's surface is not");
      }
  }
  if (n.dot(eye - p0) < 0) n = -n;
  return Vec4(n.x(), n.y(), n.z(), -n.dot(p0));
}

void Renderer::prepare() {
  const auto t0 = Clock::now();
  const Mat4 view_inv = pass_.view.inverse();
  eye_world_ = view_inv.block<3, 1>(0, 3);
  world_to_eye_ = pass_.view.block<3, 3>(0, 0);
  eye_to_world_ = world_to_eye_.inverse();
  inv_view_proj_ = (pass_.projection * pass_.view).inverse();
  // What the render will allocate, estimated before anything is: per vertex its parameter,
  // position, clip and window coordinates; per triangle its indices and set-up record; the
  // framebuffer. Over the memory budget the scene is refused (core/limits.hpp).
  {
    double bytes =
        static_cast<double>(st_.width) * st_.height * (st_.target == RenderTarget::rgba8 ? 4 : 16);
    for (std::size_t oi = 0; oi < world_.objects.size(); ++oi) {
      const RenderObject& ob = world_.objects[oi];
      const double n = std::max(1, ob.resolution), m = ob.resolution_v > 0 ? ob.resolution_v : n;
      const double faces = std::max(1, ob.surface.face_count());
      bytes += faces * ((n + 1) * (m + 1) * 120.0 + 2 * n * m * 210.0);
    }
    check_memory(static_cast<std::size_t>(std::min(bytes, 1e18)),
                 "render: the scene (tessellations and framebuffer)");
  }
  objects_.resize(world_.objects.size());
  for (std::size_t oi = 0; oi < world_.objects.size(); ++oi) {
    const RenderObject& ob = world_.objects[oi];
    Prepared& P = objects_[oi];
    P.ob = &ob;
    P.env.reset(), P.mirror.reset();
    P.translucent = false;
    if (static_cast<int>(oi) == pass_.exclude) {
      P.t.parameter.clear(), P.t.face.clear(), P.t.mesh.triangles.clear();
      continue;
    }
    if (ob.displace && !ob.bump)
      throw std::invalid_argument("render: object " + std::to_string(oi) +
                                  " is displaced but has no bump");
    TessellateOptions to;
    to.resolution = ob.resolution;
    to.resolution_v = ob.resolution_v;
    tessellate_grid(ob.surface, to, P.t);  // into the reused buffers
    P.mv = pass_.view * ob.model;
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
    const std::size_t n = objects_[oi].t.parameter.size();
    objects_[oi].t.mesh.positions.resize(n);
    objects_[oi].clip.resize(n);
    objects_[oi].win.resize(n);
    objects_[oi].inside.resize(n);
    for (std::size_t s = 0; s < n; s += kVertexBlock)
      blocks.push_back({static_cast<int>(oi), s, std::min(kVertexBlock, n - s)});
  }
  const DisplacementPtr& flat = flat_displacement();
  detail::parallel_for(static_cast<int>(blocks.size()), threads_, [&](int b) {
    const Block& B = blocks[static_cast<std::size_t>(b)];
    Prepared& P = objects_[static_cast<std::size_t>(B.object)];
    std::vector<double> u(B.count), v(B.count);
    for (std::size_t k = 0; k < B.count; ++k)
      u[k] = P.t.parameter[B.first + k].x(), v[k] = P.t.parameter[B.first + k].y();
    const std::span<Vec3> pos(P.t.mesh.positions.data() + B.first, B.count);
    const std::span<const int> faces(P.t.face.data() + B.first, B.count);
    if (P.ob->displace)
      displace_batch(P.ob->surface, P.ob->bump, faces, u, v, NormalMethod::exact, pos, {});
    else
      displace_batch(P.ob->surface, flat, faces, u, v, NormalMethod::none, pos, {});
    const Mat4 mvp = pass_.projection * P.mv;
    for (std::size_t k = 0; k < B.count; ++k) {
      const Vec4 c = mvp * pos[k].homogeneous();
      P.clip[B.first + k] = c;
      const bool in = c.allFinite() && raster::inside_frustum(c) &&
                      (!pass_.clip_plane || pass_.clip_plane->dot(c) >= 0);
      P.inside[B.first + k] = in;
      if (in) P.win[B.first + k] = raster::to_window(c, st_.width, st_.height);
    }
  });
  for (std::size_t oi = 0; oi < objects_.size(); ++oi) {
    Prepared& P = objects_[oi];
    if (P.t.parameter.empty()) continue;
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
    // Environments.
    const Material& m = P.ob->material;
    if (m.reflection == Reflection::none) continue;
    if (!pass_.reflections || m.reflection == Reflection::environment) {
      P.env = m.environment ? m.environment : world_.environment;
      continue;
    }
    const auto t_pass = Clock::now();
    RenderSettings sub = st_;
    sub.progress = nullptr;
    Pass inner;
    inner.lights = pass_.lights;
    inner.reflections = false;
    inner.exclude = static_cast<int>(oi);
    if (m.reflection == Reflection::capture) {
      const Vec3 center = (P.ob->model * (0.5 * (lo + hi)).homogeneous()).head<3>();
      std::optional<BoxProjection> box;
      if (m.capture_box) box = BoxProjection{m.capture_box->lo, m.capture_box->hi, center};
      // Clip planes from the other objects' bounds (fixed ones clipped rooms over 100 units).
      // Their boxes are final: every object's vertices were computed above.
      std::vector<std::pair<Vec3, Vec3>> boxes;
      for (std::size_t k = 0; k < objects_.size(); ++k)
        if (k != oi && !objects_[k].t.parameter.empty())
          boxes.emplace_back(objects_[k].world_lo, objects_[k].world_hi);
      auto [near, far] = capture_clip_range(center, boxes);
      if (m.capture_near > 0) near = m.capture_near;
      if (m.capture_far > 0) far = m.capture_far;
      P.env = std::make_shared<CubeMap>(capture_faces(world_, pass_.lights, center, m.capture_size,
                                                      st_, static_cast<int>(oi), near, far),
                                        box);
    } else {  // planar mirror: render the world reflected in the plane, cut at the plane
      const Vec4 plane = mirror_plane(*P.ob, eye_world_);
      const Vec3 n = plane.head<3>();
      Mat4 R = Mat4::Identity();
      R.block<3, 3>(0, 0) -= 2 * n * n.transpose();
      R.block<3, 1>(0, 3) = -2 * plane.w() * n;
      inner.view = pass_.view * R;
      inner.projection = pass_.projection;
      inner.flip_winding = !pass_.flip_winding;
      // World plane π·X ≥ 0 (the eye's side) in the reflected pass's clip coordinates.
      const Mat4 to_world = (inner.projection * inner.view).inverse();
      inner.clip_plane = (plane.transpose() * to_world).transpose();
      sub.target = RenderTarget::float32;
      P.mirror = std::make_shared<Image>(render_pass(world_, sub, inner, nullptr));
      P.env = world_.environment;
    }
    if (stats_) stats_->passes_ms += ms_since(t_pass);
  }
  if (stats_) stats_->tessellate_ms += ms_since(t0) - stats_->passes_ms;
}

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
  std::size_t next = 0;
  for (std::size_t oi = 0; oi < objects_.size(); ++oi) {
    const int n = static_cast<int>(objects_[oi].t.mesh.triangles.size());
    for (int s = 0; s < n; s += kChunkTriangles) {
      Chunk& c = chunks_[next];
      c.object = static_cast<int>(oi), c.first = s, c.count = std::min(kChunkTriangles, n - s);
      c.tris.clear(), c.clip_bary.clear();
      object_chunks_[oi].push_back(static_cast<int>(next++));
    }
  }
  const bool cull = st_.cull_back;
  const bool flip = pass_.flip_winding;
  const Vec4* user_plane = pass_.clip_plane ? &*pass_.clip_plane : nullptr;
  const int W = st_.width, H = st_.height;
  detail::parallel_for(static_cast<int>(chunks_.size()), threads_, [&](int ci) {
    Chunk& c = chunks_[static_cast<std::size_t>(ci)];
    const Prepared& P = objects_[static_cast<std::size_t>(c.object)];
    c.tris.reserve(static_cast<std::size_t>(c.count));
    const auto add = [&](const raster::WinVertex(&w)[3], int triangle, int clip) {
      Tri t;
      // A mirrored pass culls the other winding: set up the triangle with its vertices swapped
      // (the weights follow the slots, so the mapping back to the triangle stays right).
      if (!raster::setup(w, cull && !flip, W, H, t.s)) return;
      if (cull && flip && t.s.front) return;
      t.object = c.object, t.triangle = triangle, t.clip = clip;
      c.tris.push_back(t);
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
      const Vec4 clip[3] = {P.clip[a], P.clip[b], P.clip[d]};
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
  });
  if (stats_) {
    stats_->geometry_ms += ms_since(t0);
    for (const Chunk& c : chunks_) stats_->triangles += static_cast<long long>(c.tris.size());
  }
}

Eigen::Vector4d Renderer::background(int x, int y) const {
  if (!st_.background_environment || !world_.environment) return st_.clear;
  const Vec4 ndc(2 * (x + 0.5) / st_.width - 1, 2 * (y + 0.5) / st_.height - 1, 1, 1);
  const Vec4 far = inv_view_proj_ * ndc;
  EnvironmentQuery q;
  q.world_direction = (far.head<3>() / far.w() - eye_world_).normalized();
  q.eye_direction = world_to_eye_ * q.world_direction;
  q.world_point = eye_world_;
  q.world_to_eye = world_to_eye_;
  Eigen::Vector4d c = world_.environment->lookup(q);
  c[3] = 1;
  return c;
}

void Renderer::shade(const Prepared& P, std::span<const Frag> frags,
                     std::vector<Eigen::Vector4d>& out) const {
  const RenderObject& ob = *P.ob;
  const Material& m = ob.material;
  const std::size_t n = frags.size();
  // Scratch reused across tiles by each thread (no allocation in the steady state).
  thread_local std::vector<int> face;
  thread_local std::vector<double> u, v;
  thread_local std::vector<Vec2> dst_dx, dst_dy;
  thread_local std::vector<Vec3> points, normals;
  face.resize(n), u.resize(n), v.resize(n), points.resize(n), normals.resize(n);
  const bool textured = m.texture != nullptr;
  if (textured) dst_dx.resize(n), dst_dy.resize(n);
  // (face, u, v) at window point (x, y). A pixel center covered on the snapped grid may lie a
  // hair outside the exact triangle (its weights slightly negative: −1.4e-5 was seen on a
  // displaced cube's edge), so the weights are clamped to the triangle and the result to the
  // face's domain, which every vertex of the triangle lies in. `clamp` is false for the
  // footprint's neighbor points, which are differences, not evaluation points.
  const auto param_at = [&](const Tri& t, double x, double y, int& f, bool clamp) {
    Vec3 b = raster::perspective_weights(t.s, x, y);
    if (t.clip >= 0) {
      const auto& cb =
          chunks_[static_cast<std::size_t>(object_chunks_[static_cast<std::size_t>(
                      t.object)][static_cast<std::size_t>((t.triangle) / kChunkTriangles)])]
              .clip_bary[static_cast<std::size_t>(t.clip)];
      b = b[0] * cb[0] + b[1] * cb[1] + b[2] * cb[2];
    }
    if (clamp && (b.array() < 0).any()) {
      b = b.cwiseMax(0.0);
      b /= b.sum();  // > 0: the weights summed to 1 before clamping
    }
    const auto& tri = P.t.mesh.triangles[static_cast<std::size_t>(t.triangle)];
    f = P.t.face[static_cast<std::size_t>(tri[0])];
    Vec2 q = Vec2::Zero();
    for (int k = 0; k < 3; ++k)
      q += b[k] * P.t.parameter[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
    return clamp ? ob.surface.clamp_to_face(f, q) : q;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const Frag& fr = frags[k];
    const double cx = fr.x + 0.5, cy = fr.y + 0.5;
    const Vec2 q = param_at(*fr.tri, cx, cy, face[k], true);
    u[k] = q.x(), v[k] = q.y();
    if (textured) {  // the footprint, from the same triangle one pixel over (as a GPU quad does)
      const Domain d = ob.surface.face(face[k]).domain();
      const Vec2 scale(1 / d.u_extent(), 1 / d.v_extent());
      int f2;
      dst_dx[k] = (param_at(*fr.tri, cx + 1, cy, f2, false) - q).cwiseProduct(scale);
      dst_dy[k] = (param_at(*fr.tri, cx, cy + 1, f2, false) - q).cwiseProduct(scale);
    }
  }
  const bool bumped = ob.bump && m.bump_method != NormalMethod::none;
  displace_batch(ob.surface, bumped || ob.displace ? ob.bump : flat_displacement(),
                 std::span<const int>(face.data(), n), std::span<const double>(u.data(), n),
                 std::span<const double>(v.data(), n),
                 bumped ? m.bump_method : (ob.displace ? NormalMethod::exact : NormalMethod::none),
                 std::span<Vec3>(points.data(), n), std::span<Vec3>(normals.data(), n),
                 ob.displace ? PointMode::displaced : PointMode::surface);
  out.resize(n);
  const double alpha = std::clamp(m.opacity, 0.0, 1.0);
  thread_local lighting::Batch B;
  B.resize(n);
  double affine[12], nm[9];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) affine[4 * r + c] = P.mv(r, c);
    for (int c = 0; c < 3; ++c) nm[3 * r + c] = P.normal_matrix(r, c);
  }
  lighting::transform(affine, nm, points.data(), normals.data(), !st_.cull_back || P.translucent,
                      B);
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 kd = m.albedo;
    if (textured) {
      const Domain d = ob.surface.face(face[k]).domain();
      const Eigen::Vector4d c =
          m.texture->sample((u[k] - d.u0) / d.u_extent(), (v[k] - d.v0) / d.v_extent(), dst_dx[k],
                            dst_dy[k], m.sampler);
      kd = kd.cwiseProduct(c.head<3>());
    }
    if (m.solid)
      kd = kd.cwiseProduct(solid_color(*m.solid, points[k], m.solid_colors[0], m.solid_colors[1]));
    B.kr[k] = kd.x(), B.kg[k] = kd.y(), B.kb[k] = kd.z();
  }
  lighting::ambient(st_.ambient, B);
  const lighting::Model model = m.shading == ShadingModel::lambert ? lighting::Model::lambert
                                : m.shading == ShadingModel::phong ? lighting::Model::phong
                                                                   : lighting::Model::blinn_phong;
  for (const EyeLight& l : lights_)
    lighting::add_light(l.position, l.directional, l.color, model, m.specular, m.shininess, B);
  const double r = std::clamp(m.reflectivity, 0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 color(B.cr[k], B.cg[k], B.cb[k]);
    if (m.reflection != Reflection::none) {
      Eigen::Vector4d e = Eigen::Vector4d::Zero();
      const Vec3 nn(B.nx[k], B.ny[k], B.nz[k]), V(B.vx[k], B.vy[k], B.vz[k]);
      if (P.mirror) {
        e = P.mirror->texel(frags[k].x, frags[k].y);
      } else if (P.env) {
        EnvironmentQuery q;
        q.eye_direction = 2 * nn.dot(V) * nn - V;
        q.world_direction = eye_to_world_ * q.eye_direction;
        q.world_point = (ob.model * points[k].homogeneous()).head<3>();
        q.world_to_eye = world_to_eye_;
        e = glossy_lookup(*P.env, q, m.gloss);
      }
      color = (1 - r) * color + r * e.head<3>();
    }
    out[k] = Eigen::Vector4d(std::clamp(color.x(), 0.0, 1.0), std::clamp(color.y(), 0.0, 1.0),
                             std::clamp(color.z(), 0.0, 1.0), alpha);
  }
}

void Renderer::tile(int t, Framebuffer& fb) {
  const int tx = t % tiles_x_, ty = t / tiles_x_;
  const int x0 = tx * kTile, y0 = ty * kTile;
  const int x1 = std::min(st_.width, x0 + kTile) - 1, y1 = std::min(st_.height, y0 + kTile) - 1;
  const int tw = x1 - x0 + 1;
  const std::size_t npix = static_cast<std::size_t>(tw) * static_cast<std::size_t>(y1 - y0 + 1);
  thread_local std::vector<double> depth;
  thread_local std::vector<const Tri*> id;
  depth.assign(npix, std::numeric_limits<double>::infinity());
  id.assign(npix, nullptr);
  const auto local = [&](int x, int y) {
    return static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(tw) +
           static_cast<std::size_t>(x - x0);
  };
  const auto global = [&](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(st_.width) +
           static_cast<std::size_t>(x);
  };
  // Visibility of the opaque objects, in submission order.
  for (const Chunk& c : chunks_) {
    if (objects_[static_cast<std::size_t>(c.object)].translucent) continue;
    for (std::uint32_t k = c.bin_offset[static_cast<std::size_t>(t)];
         k < c.bin_offset[static_cast<std::size_t>(t) + 1]; ++k) {
      const Tri& tr = c.tris[c.bin_items[k]];
      raster::scan(tr.s, x0, y0, x1, y1, [&](int x, int y) {
        const double z = raster::depth_at(tr.s, x + 0.5, y + 0.5);
        const std::size_t p = local(x, y);
        if (z < depth[p]) depth[p] = z, id[p] = &tr;
      });
    }
  }
  // Shading, batched per object.
  thread_local std::vector<Frag> frags;
  thread_local std::vector<Eigen::Vector4d> colors;
  long long shaded = 0;
  for (std::size_t oi = 0; oi < objects_.size(); ++oi) {
    frags.clear();
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Tri* tr = id[local(x, y)];
        if (tr && tr->object == static_cast<int>(oi))
          frags.push_back({x, y, tr, depth[local(x, y)]});
      }
    if (frags.empty()) continue;
    shade(objects_[oi], frags, colors);
    for (std::size_t k = 0; k < frags.size(); ++k) {
      Eigen::Vector4d c = colors[k];
      c[3] = 1;  // opaque
      store(fb, global(frags[k].x, frags[k].y), c);
    }
    shaded += static_cast<long long>(frags.size());
  }
  const bool env_bg = st_.background_environment && world_.environment;
  std::uint8_t clear8[4];
  for (int k = 0; k < 4; ++k) clear8[k] = to_unorm8(st_.clear[k]);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (id[local(x, y)]) continue;
      const std::size_t p = global(x, y);
      if (env_bg)
        store(fb, p, background(x, y));
      else if (fb.target == RenderTarget::rgba8)
        std::copy(clear8, clear8 + 4, &fb.rgba8[4 * p]);
      else
        for (std::size_t k = 0; k < 4; ++k)
          fb.rgbaf[4 * p + k] = static_cast<float>(st_.clear[static_cast<Eigen::Index>(k)]);
    }
  // Translucent objects, back to front, blended.
  for (int oi : translucent_order_) {
    const Prepared& P = objects_[static_cast<std::size_t>(oi)];
    const Material& m = P.ob->material;
    frags.clear();
    for (int ci : object_chunks_[static_cast<std::size_t>(oi)]) {
      const Chunk& c = chunks_[static_cast<std::size_t>(ci)];
      for (std::uint32_t k = c.bin_offset[static_cast<std::size_t>(t)];
           k < c.bin_offset[static_cast<std::size_t>(t) + 1]; ++k) {
        const Tri& tr = c.tris[c.bin_items[k]];
        raster::scan(tr.s, x0, y0, x1, y1, [&](int x, int y) {
          const double z = raster::depth_at(tr.s, x + 0.5, y + 0.5);
          const std::size_t p = local(x, y);
          if (!(z < depth[p])) return;
          if (m.depth_write) depth[p] = z;
          frags.push_back({x, y, &tr, z});
        });
      }
    }
    if (frags.empty()) continue;
    shade(P, frags, colors);
    BlendState bs;
    if (m.blend) {
      bs = *m.blend;
    } else {
      bs.src_rgb = bs.src_alpha = BlendFactor::src_alpha;
      bs.dst_rgb = bs.dst_alpha = BlendFactor::one_minus_src_alpha;
    }
    for (std::size_t k = 0; k < frags.size(); ++k) {
      const std::size_t p = global(frags[k].x, frags[k].y);
      if (fb.target == RenderTarget::rgba8) {
        const Rgba8 src = {to_unorm8(colors[k][0]), to_unorm8(colors[k][1]),
                           to_unorm8(colors[k][2]), to_unorm8(colors[k][3])};
        const Rgba8 dst = {fb.rgba8[4 * p], fb.rgba8[4 * p + 1], fb.rgba8[4 * p + 2],
                           fb.rgba8[4 * p + 3]};
        const Rgba8 r = blend8(bs, src, dst);
        for (std::size_t c = 0; c < 4; ++c) fb.rgba8[4 * p + c] = r[c];
      } else {
        const Eigen::Vector4d dst(fb.rgbaf[4 * p], fb.rgbaf[4 * p + 1], fb.rgbaf[4 * p + 2],
                                  fb.rgbaf[4 * p + 3]);
        const Eigen::Vector4d r = blend(bs, colors[k], dst);
        for (std::size_t c = 0; c < 4; ++c)
          fb.rgbaf[4 * p + c] = static_cast<float>(r[static_cast<Eigen::Index>(c)]);
      }
    }
    shaded += static_cast<long long>(frags.size());
  }
  if (stats_) {
#pragma omp atomic
    stats_->fragments_shaded += shaded;
  }
}

void Renderer::run() {
  const int W = st_.width, H = st_.height;
  if (W < 1 || H < 1 || W > 16384 || H > 16384)
    throw std::invalid_argument("render: width and height must be 1 … 16384, got " +
                                std::to_string(W) + " x " + std::to_string(H));
  if (!pass_.view.allFinite() || !pass_.projection.allFinite())
    throw std::invalid_argument("render: the camera has a non-finite matrix");
  for (const WorldLight& l : pass_.lights)
    lights_.push_back({l.directional
                           ? Vec3((pass_.view.block<3, 3>(0, 0) * l.position).normalized())
                           : Vec3((pass_.view * l.position.homogeneous()).head<3>()),
                       l.color, l.directional});
  prepare();
  setup_chunks();
  for (std::size_t oi = 0; oi < objects_.size(); ++oi)
    if (objects_[oi].translucent && static_cast<int>(oi) != pass_.exclude)
      translucent_order_.push_back(static_cast<int>(oi));
  if (st_.sort_translucent)
    std::stable_sort(translucent_order_.begin(), translucent_order_.end(), [&](int a, int b) {
      return objects_[static_cast<std::size_t>(a)].sort_key <
             objects_[static_cast<std::size_t>(b)].sort_key;
    });
  const auto t0 = Clock::now();
  Framebuffer& fb = fb_;
  fb.W = W, fb.H = H, fb.target = st_.target;
  const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 4;
  // Every pixel is written (shaded or background): a reused buffer needs no clearing.
  if (fb.target == RenderTarget::rgba8)
    fb.rgba8.resize(n), fb.rgbaf.clear();
  else
    fb.rgbaf.resize(n), fb.rgba8.clear();
  const int tiles = tiles_x_ * tiles_y_;
  // Progress: the count is taken and reported under one lock, so reports arrive in order
  // (counted outside it, a slow callback saw 20 of 20 renders out of order and 4 never saw 1.0)
  // and the last one is tiles / tiles = 1.0 exactly.
  int done = 0;
  std::mutex progress_mutex;
  detail::parallel_for(tiles, threads_, [&](int t) {
    tile(t, fb);
    if (st_.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      st_.progress(static_cast<double>(++done) / tiles);
    }
  });
  if (stats_) stats_->raster_shade_ms += ms_since(t0);
}

// Renders into `ws` (a cache's or a temporary one).
const Framebuffer& render_into(Workspace& ws, const World& world, const RenderSettings& st,
                               const Pass& pass, RenderStats* stats) {
  const int threads = st.threads > 0 ? st.threads : omp_get_max_threads();
  Renderer r(world, st, pass, threads, stats, ws);
  r.run();
  return ws.fb;
}

Framebuffer render_framebuffer(const World& world, const RenderSettings& st, const Pass& pass,
                               RenderStats* stats) {
  Workspace ws;
  render_into(ws, world, st, pass, stats);
  return std::move(ws.fb);
}

Image to_image(const Framebuffer& fb) {
  Image img(fb.W, fb.H, 4);
  if (fb.target == RenderTarget::rgba8)
    for (std::size_t i = 0; i < fb.rgba8.size(); ++i)
      img.data()[i] = static_cast<float>(fb.rgba8[i]) / 255.0f;
  else
    std::copy(fb.rgbaf.begin(), fb.rgbaf.end(), img.data());
  return img;
}

Image render_pass(const World& world, const RenderSettings& st, const Pass& pass,
                  RenderStats* stats) {
  return to_image(render_framebuffer(world, st, pass, stats));
}

Pass main_pass(const World& world, const Mat4& view, const Mat4& projection) {
  Pass pass;
  pass.view = view, pass.projection = projection;
  pass.lights = to_world(world.lights, view);
  return pass;
}

}  // namespace

struct RenderCache::Impl {
  Workspace ws;
};
RenderCache::RenderCache() : impl_(std::make_unique<Impl>()) {}
RenderCache::~RenderCache() = default;
RenderCache::RenderCache(RenderCache&&) noexcept = default;
RenderCache& RenderCache::operator=(RenderCache&&) noexcept = default;

Image render(const World& world, const Mat4& view, const Mat4& projection,
             const RenderSettings& settings, RenderStats* stats, RenderCache* cache) {
  if (stats) *stats = {};
  const Pass pass = main_pass(world, view, projection);
  if (!cache) return render_pass(world, settings, pass, stats);
  return to_image(render_into(cache->impl().ws, world, settings, pass, stats));
}

Rgba8Image render_rgba8(const World& world, const Mat4& view, const Mat4& projection,
                        RenderSettings settings, RenderStats* stats, RenderCache* cache) {
  if (stats) *stats = {};
  settings.target = RenderTarget::rgba8;
  const Pass pass = main_pass(world, view, projection);
  if (!cache) {
    Framebuffer fb = render_framebuffer(world, settings, pass, stats);
    return {fb.W, fb.H, std::move(fb.rgba8)};
  }
  const Framebuffer& fb = render_into(cache->impl().ws, world, settings, pass, stats);
  return {fb.W, fb.H, fb.rgba8};
}

void render_rgba8(const World& world, const Mat4& view, const Mat4& projection,
                  RenderSettings settings, Rgba8Image& out, RenderCache& cache,
                  RenderStats* stats) {
  if (stats) *stats = {};
  settings.target = RenderTarget::rgba8;
  const Framebuffer& fb =
      render_into(cache.impl().ws, world, settings, main_pass(world, view, projection), stats);
  out.width = fb.W, out.height = fb.H;
  out.data.resize(fb.rgba8.size());
  std::copy(fb.rgba8.begin(), fb.rgba8.end(), out.data.begin());
}

Image render(const std::vector<RenderObject>& objects, const Mat4& view, const Mat4& projection,
             const std::vector<Light>& lights, const RenderSettings& settings) {
  World w;
  w.objects = objects;
  w.lights = lights;
  return render(w, view, projection, settings);
}

std::pair<double, double> capture_clip_range(const Vec3& center,
                                             const std::vector<std::pair<Vec3, Vec3>>& boxes) {
  double far = 0;
  for (const auto& [lo, hi] : boxes)
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                        (c & 4) ? hi.z() : lo.z());
      if (corner.allFinite()) far = std::max(far, (corner - center).norm());
    }
  far = far > 0 ? 1.01 * far : 1.0;
  return {far * 1e-5, far};
}

CubeMap capture_cube_map(const World& world, const Mat4& view, const Vec3& center, int size,
                         const RenderSettings& settings, int exclude, double near, double far) {
  if (!(near > 0) || !(far > 0)) {
    // The objects' bounds, from the vertices the capture will render.
    std::vector<std::pair<Vec3, Vec3>> boxes;
    for (std::size_t k = 0; k < world.objects.size(); ++k) {
      if (static_cast<int>(k) == exclude) continue;
      const RenderObject& ob = world.objects[k];
      TessellateOptions to;
      to.resolution = ob.resolution, to.resolution_v = ob.resolution_v;
      const Tessellation t = tessellate_grid(ob.surface, to);
      std::vector<double> u(t.parameter.size()), v(t.parameter.size());
      for (std::size_t i = 0; i < u.size(); ++i)
        u[i] = t.parameter[i].x(), v[i] = t.parameter[i].y();
      std::vector<Vec3> p(u.size());
      displace_batch(ob.surface, ob.displace ? ob.bump : flat_displacement(), t.face, u, v,
                     ob.displace ? NormalMethod::exact : NormalMethod::none, p, {});
      Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (const Vec3& x : p) {
        const Vec3 w = (ob.model * x.homogeneous()).head<3>();
        lo = lo.cwiseMin(w), hi = hi.cwiseMax(w);
      }
      if (!p.empty()) boxes.emplace_back(lo, hi);
    }
    const auto range = capture_clip_range(center, boxes);
    if (!(near > 0)) near = range.first;
    if (!(far > 0)) far = range.second;
  }
  return CubeMap(capture_faces(world, to_world(world.lights, view), center, size, settings, exclude,
                               near, far));
}

}  // namespace wrinkle::raster
