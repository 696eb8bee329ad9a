// Shading a batch of one object's fragments: perspective-correct weights → (face, u, v) clamped
// to the face, the exact surface and bump by displace_batch, the SoA lighting loops, textures
// and reflections; and the background of uncovered pixels.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "detail/lighting.hpp"
#include "detail/pipeline.hpp"
#include "wrinkle/surface/frame.hpp"
#include "wrinkle/texture/solid.hpp"

namespace wrinkle::detail::pipeline {

namespace {

// The (u, v) steps of an isotropic footprint as wide as the longer axis of (ax, ay): what a
// mip level chosen as GL chooses it (by the longer axis) averages over.
Footprint isotropic(const Vec2& ax, const Vec2& ay) {
  const double r = std::max(ax.norm(), ay.norm());
  if (!(r > 0)) return {};
  const Vec2 e = (ax.norm() >= ay.norm() ? ax : ay) / r;
  return {r * e, r * Vec2(-e.y(), e.x())};
}

}  // namespace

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
  thread_local std::vector<Vec2> st, dst_dx, dst_dy;
  thread_local std::vector<Vec3> points, normals;
  face.resize(n), u.resize(n), v.resize(n), points.resize(n), normals.resize(n);
  const bool textured = m.texture != nullptr;
  if (textured) st.resize(n), dst_dx.resize(n), dst_dy.resize(n);
  const bool bumped = ob.bump && m.bump_method != NormalMethod::none;
  const SpecularAA aa = m.specular_aa.value_or(st_.specular_aa);
  const bool filtered =
      aa != SpecularAA::none && bumped && m.specular > 0 && m.shading != ShadingModel::lambert;
  thread_local std::vector<Vec2> fax, fay;  // the pixel's (u, v) steps along x and y
  if (filtered) fax.resize(n), fay.resize(n);
  // (face, u, v) at window point (x, y). A pixel center covered on the snapped grid may lie a
  // hair outside the exact triangle (its weights slightly negative: −1.4e-5 was seen on a
  // displaced cube's edge), so the weights are clamped to the triangle and the result to the
  // face's domain, which every vertex of the triangle lies in. With MSAA the center may lie
  // well outside the triangle (a sample covered, the center not): GL extrapolates the
  // attributes there, and so do the weights here (measured against llvmpipe's 4x render of
  // bench/scenes/torus_bump.json, over the pixels 4x changes: 52.8 dB, clamping to the
  // triangle 36.7 dB); the (u, v) is still clamped to the face's domain, where the surface is
  // defined. `clamp` is false for the footprint's neighbor points, which are differences, not
  // evaluation points.
  const bool extrapolate = st_.samples > 1;
  // A clipped triangle's vertices as weights of the original triangle's (t.clip ≥ 0).
  const auto clip_bary = [&](const Tri& t) -> const std::array<Vec3, 3>& {
    return chunks_[static_cast<std::size_t>(object_chunks_[static_cast<std::size_t>(
                       t.object)][static_cast<std::size_t>(t.triangle / kChunkTriangles)])]
        .clip_bary[static_cast<std::size_t>(t.clip)];
  };
  // The footprint of specular filtering: the derivatives of the drawn triangle's (u, v) along x
  // and y, times the pass's footprint step (the weights' derivatives in closed form; textures
  // keep the difference one pixel over, as a GPU quad takes it).
  const auto steps_from = [&](const Tri& t, Vec3 bx, Vec3 by, double h, Vec2& ax, Vec2& ay) {
    if (t.clip >= 0) {
      const auto& cb = clip_bary(t);
      bx = bx[0] * cb[0] + bx[1] * cb[1] + bx[2] * cb[2];
      by = by[0] * cb[0] + by[1] * cb[1] + by[2] * cb[2];
    }
    if (P.direct) {
      ax = h * Vec2(bx[1], bx[2]), ay = h * Vec2(by[1], by[2]);
      return;
    }
    const auto& tri = P.t.mesh.triangles[static_cast<std::size_t>(t.triangle)];
    double xu = 0, xv = 0, yu = 0, yv = 0;  // in registers: ax, ay are the caller's arrays
    for (int k = 0; k < 3; ++k) {
      const Vec2& pk = P.t.parameter[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
      xu += bx[k] * pk.x(), xv += bx[k] * pk.y(), yu += by[k] * pk.x(), yv += by[k] * pk.y();
    }
    ax = Vec2(h * xu, h * xv), ay = Vec2(h * yu, h * yv);
  };
  // With `steps` (ax, ay), the footprint's steps from the same weights.
  const auto param_at = [&](const Tri& t, double x, double y, int& f, bool clamp,
                            Vec3* on_triangle = nullptr, Vec2* steps = nullptr) {
    Vec3 b;
    if (steps) {
      Vec3 bx, by;
      raster::perspective_weights_and_derivatives(t.s, x, y, b, bx, by);
      steps_from(t, bx, by, pass_.footprint, steps[0], steps[1]);
    } else {
      b = raster::perspective_weights(t.s, x, y);
    }
    if (t.clip >= 0) {
      const auto& cb = clip_bary(t);
      b = b[0] * cb[0] + b[1] * cb[1] + b[2] * cb[2];
    }
    if (on_triangle) {  // the drawn triangle's point on the pixel's ray (object space)
      const auto& tri = P.t.mesh.triangles[static_cast<std::size_t>(t.triangle)];
      Vec3 o = Vec3::Zero();  // in registers, stored once
      for (int k = 0; k < 3; ++k)
        o += b[k] * P.t.mesh.positions[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
      *on_triangle = o;
    }
    if (clamp && !extrapolate && (b.array() < 0).any()) {
      b = b.cwiseMax(0.0);
      b /= b.sum();  // > 0: the weights summed to 1 before clamping
    }
    Vec2 q;
    if (P.direct) {  // a mesh drawn as it is: triangle i is face i, (u, v) its weights
      f = t.triangle;
      q = Vec2(b[1], b[2]);
      // Clamped weights are ≥ 0 and sum to 1: only u + v can be past 1, by a rounding.
      return clamp && (q.x() + q.y() > 1 || (extrapolate && (q.x() < 0 || q.y() < 0)))
                 ? P.domains[static_cast<std::size_t>(f)].clamp(q)
                 : q;
    } else {
      const auto& tri = P.t.mesh.triangles[static_cast<std::size_t>(t.triangle)];
      f = P.t.face[static_cast<std::size_t>(tri[0])];
      q = Vec2::Zero();
      for (int k = 0; k < 3; ++k)
        q += b[k] * P.t.parameter[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
    }
    return clamp ? P.domains[static_cast<std::size_t>(f)].clamp(q) : q;
  };
  bool shadowed = false;
  for (const auto& sm : shadows_) shadowed = shadowed || sm != nullptr;
  thread_local std::vector<Vec3> on_triangle;
  if (shadowed) on_triangle.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Frag& fr = frags[k];
    const double cx = fr.x + 0.5, cy = fr.y + 0.5;
    Vec2 steps[2];
    const Vec2 q = param_at(*fr.tri, cx, cy, face[k], true, shadowed ? &on_triangle[k] : nullptr,
                            filtered && !textured ? steps : nullptr);
    u[k] = q.x(), v[k] = q.y();
    if (filtered && !textured) {
      fax[k] = steps[0], fay[k] = steps[1];
      continue;
    }
    if (textured) {  // the footprint, from the same triangle one pixel over (as a GPU quad does)
      int f2;
      const double h = pass_.footprint;
      const Vec2 du = param_at(*fr.tri, cx + h, cy, f2, false) - q,
                 dv = param_at(*fr.tri, cx, cy + h, f2, false) - q;
      if (filtered) fax[k] = du, fay[k] = dv;
      const Surface& sf = ob.surface.face(face[k]);
      std::optional<UVSample> uv;
      if (ob.surface.bump_in_uv_space) uv = sf.texture_coordinates(q.x(), q.y());
      if (uv) {  // the chain rule through the texture coordinates
        st[k] = uv->st;
        dst_dx[k] = uv->st_u * du.x() + uv->st_v * du.y();
        dst_dy[k] = uv->st_u * dv.x() + uv->st_v * dv.y();
      } else {
        const Domain d = sf.domain();
        const Vec2 scale(1 / d.u_extent(), 1 / d.v_extent());
        st[k] = Vec2((q.x() - d.u0) / d.u_extent(), (q.y() - d.v0) / d.v_extent());
        dst_dx[k] = du.cwiseProduct(scale);
        dst_dy[k] = dv.cwiseProduct(scale);
      }
      if (!m.texture_transform.identity()) {
        st[k] = m.texture_transform.apply(st[k]);
        dst_dx[k] = m.texture_transform.apply_linear(dst_dx[k]);
        dst_dy[k] = m.texture_transform.apply_linear(dst_dy[k]);
      }
    }
  }
  // Specular anti-aliasing: each normal becomes the pixel's mean normal, and the normals'
  // spread over the pixel is kept for the lobe (after the transform to eye space, below); one
  // pass over the points gives both.
  thread_local std::vector<Footprint> fps;
  thread_local std::vector<double> spread_soa[7];  // the covariances' 6 entries and the length
  NormalSpreadArrays spreads;
  const std::span<const int> faces(face.data(), n);
  const std::span<const double> us(u.data(), n), vs(v.data(), n);
  const NormalMethod method =
      bumped ? m.bump_method : (ob.displace ? NormalMethod::exact : NormalMethod::none);
  const PointMode mode = ob.displace ? PointMode::displaced : PointMode::surface;
  if (filtered) {
    fps.resize(n);
    for (auto& x : spread_soa) x.resize(n);
    for (std::size_t j = 0; j < 6; ++j) spreads.cov[j] = spread_soa[j].data();
    spreads.length = spread_soa[6].data();
    for (std::size_t k = 0; k < n; ++k)
      fps[k] = aa == SpecularAA::toksvig ? isotropic(fax[k], fay[k]) : Footprint{fax[k], fay[k]};
    // The normals become the mean normals n̄.
    displace_spread_batch(ob.surface, ob.bump, faces, us, vs, method, fps,
                          aa == SpecularAA::footprint, std::span<Vec3>(points.data(), n),
                          std::span<Vec3>(normals.data(), n), spreads, mode);
  } else {
    displace_batch(ob.surface, bumped || ob.displace ? ob.bump : flat_displacement(), faces, us, vs,
                   method, std::span<Vec3>(points.data(), n), std::span<Vec3>(normals.data(), n),
                   mode);
  }
  out.resize(n);
  const double alpha = std::clamp(m.opacity, 0.0, 1.0);
  thread_local lighting::Batch B;
  B.resize(n);
  B.varying = B.anisotropic = false;
  double affine[12], nm[9];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) affine[4 * r + c] = P.mv(r, c);
    for (int c = 0; c < 3; ++c) nm[3 * r + c] = P.normal_matrix(r, c);
  }
  lighting::transform(affine, nm, points.data(), normals.data(), !st_.cull_back || P.translucent,
                      B);
  thread_local std::vector<double> diffuse;  // |E[n]|: what the diffuse term sees of the normal
  if (filtered) {
    diffuse.resize(n);
    lighting::spread_lobes(nm, normals.data(), spreads, m.shininess, aa == SpecularAA::toksvig,
                           m.shading == ShadingModel::blinn_phong, m.specular_aa_variance, B,
                           diffuse.data());
  }
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 kd = m.albedo;
    if (textured) {
      const Eigen::Vector4d c =
          m.texture->sample(st[k].x(), st[k].y(), dst_dx[k], dst_dy[k], m.sampler);
      kd = kd.cwiseProduct(c.head<3>());
    }
    if (m.solid)
      kd = kd.cwiseProduct(solid_color(*m.solid, points[k], m.solid_colors[0], m.solid_colors[1]));
    B.kr[k] = kd.x(), B.kg[k] = kd.y(), B.kb[k] = kd.z();
  }
  lighting::ambient(st_.ambient, B);
  if (filtered)  // the lights' diffuse term sees the mean normal, of length |E[n]|
    for (std::size_t k = 0; k < n; ++k)
      B.kr[k] *= diffuse[k], B.kg[k] *= diffuse[k], B.kb[k] *= diffuse[k];
  const lighting::Model model = m.shading == ShadingModel::lambert ? lighting::Model::lambert
                                : m.shading == ShadingModel::phong ? lighting::Model::phong
                                                                   : lighting::Model::blinn_phong;
  // Per light a weight per pixel: its shadow map's lit fraction, times the terminator term.
  const bool terminator = m.bump_terminator && bumped;
  thread_local std::vector<Vec3> base;
  thread_local std::vector<double> weight;
  if (terminator) {  // the unbumped normals n_g, to eye space
    base.resize(n);
    thread_local std::vector<Vec3> unused;
    unused.resize(n);
    displace_batch(ob.surface, flat_displacement(), std::span<const int>(face.data(), n),
                   std::span<const double>(u.data(), n), std::span<const double>(v.data(), n),
                   NormalMethod::none, std::span<Vec3>(unused.data(), n),
                   std::span<Vec3>(base.data(), n), PointMode::surface);
    for (std::size_t k = 0; k < n; ++k) {
      Vec3 g = (P.normal_matrix * base[k]).normalized();
      if (Vec3(B.nx[k], B.ny[k], B.nz[k]).dot(g) < 0) g = -g;  // the side the shading faces
      base[k] = g;
    }
  }
  for (std::size_t li = 0; li < lights_.size(); ++li) {
    const EyeLight& l = lights_[li];
    const ShadowMap* sm = li < shadows_.size() ? shadows_[li].get() : nullptr;
    if (!sm && !terminator) {
      lighting::add_light(l.position, l.directional, l.color, model, m.specular, m.shininess, B);
      continue;
    }
    weight.assign(n, 1.0);
    if (sm) {
      // Where the shading normal faces away the light adds nothing: no lookup.
      thread_local std::vector<unsigned char> facing;
      facing.resize(n);
      const double at = l.directional ? 0.0 : 1.0;
      for (std::size_t k = 0; k < n; ++k)
        facing[k] = B.nx[k] * (l.position.x() - at * B.px[k]) +
                        B.ny[k] * (l.position.y() - at * B.py[k]) +
                        B.nz[k] * (l.position.z() - at * B.pz[k]) >
                    0;
      sm->visibility_batch(ob.model, on_triangle.data(), facing.data(), n,
                           pass_.lights[li].position, l.directional, weight.data());
    }
    if (terminator)
      for (std::size_t k = 0; k < n; ++k) {
        const Vec3 nn(B.nx[k], B.ny[k], B.nz[k]);
        const Vec3 L = l.directional ? l.position
                                     : Vec3(Vec3(l.position.x() - B.px[k], l.position.y() - B.py[k],
                                                 l.position.z() - B.pz[k])
                                                .normalized());
        const double gl = base[k].dot(L), nl = nn.dot(L), gn = base[k].dot(nn);
        double G = nl > 0 && gn > 0 ? std::min(1.0, std::max(0.0, gl) / (nl * gn)) : 1.0;
        G = -G * G * G + G * G + G;
        weight[k] *= G;
      }
    lighting::add_light(l.position, l.directional, l.color, model, m.specular, m.shininess, B,
                        weight.data());
  }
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

}  // namespace wrinkle::detail::pipeline
