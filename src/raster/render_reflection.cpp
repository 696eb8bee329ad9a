// Reflection passes: the environment of each reflective object — for `capture`, six 90°
// sub-renders with clip planes from the other objects' boxes; for `planar-mirror`, the world
// reflected in the object's plane, cut at the plane — and the public capture_cube_map.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "detail/pipeline.hpp"
#include "wrinkle/core/error.hpp"

namespace wrinkle::detail::pipeline {

std::array<Image, 6> capture_faces(const World& world, const std::vector<WorldLight>& lights,
                                   const Vec3& center, int size, const RenderSettings& settings,
                                   int exclude, double near, double far) {
  if (size < 1 || size > 4096)
    throw ArgumentError("cube-map capture: size must be 1 … 4096, got " + std::to_string(size));
  if (!center.allFinite()) throw ArgumentError("cube-map capture: the center must be finite");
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
          throw ArgumentError("render: a planar mirror must be flat; this object's surface is not");
      }
  }
  if (n.dot(eye - p0) < 0) n = -n;
  return Vec4(n.x(), n.y(), n.z(), -n.dot(p0));
}

// The environment a reflective object sees: its own or the world's, or one rendered for it —
// a cube map captured at its center, or the world reflected in its plane.
void Renderer::prepare_environment(std::size_t oi, const Vec3& lo, const Vec3& hi) {
  Prepared& P = objects_[oi];
  // Environments.
  const Material& m = P.ob->material;
  if (m.reflection == Reflection::none) return;
  if (!pass_.reflections || m.reflection == Reflection::environment) {
    P.env = m.environment ? m.environment : world_.environment;
    return;
  }
  const auto t_pass = Clock::now();
  RenderSettings sub = st_;
  sub.progress = nullptr;
  Pass inner;
  inner.lights = pass_.lights;
  inner.footprint = pass_.footprint;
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
      if (k != oi && objects_[k].vertex_count() > 0)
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

}  // namespace wrinkle::detail::pipeline

namespace wrinkle::raster {

using detail::pipeline::capture_faces;
using detail::pipeline::flat_displacement;
using detail::pipeline::to_world;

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
