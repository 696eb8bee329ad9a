#include "wrinkle/texture/normal_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "../core/detail/parallel.hpp"
#include "wrinkle/surface/frame.hpp"

namespace wrinkle::texture {

TangentFrame tangent_frame(const SurfaceSample& s, const Vec3& n) {
  Vec3 t = s.p_u - n * n.dot(s.p_u);
  if (t.squaredNorm() == 0) t = n.unitOrthogonal();  // degenerate p_u: any tangent
  t.normalize();
  return {t, n.cross(t), n};
}

Image bake_normal_map(const Surface& surface, const DisplacementPtr& bump, const BakeOptions& o) {
  const detail::ThreadScope scope(o.threads);
  Image img(o.width, o.height, 3);
  const std::size_t n = static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height);
  std::vector<double> u(n), v(n);
  const Domain d = surface.domain();
  for (int j = 0; j < o.height; ++j)
    for (int i = 0; i < o.width; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(o.width) +
                            static_cast<std::size_t>(i);
      u[k] = d.u0 + d.u_extent() * (i + 0.5) / o.width;
      v[k] = d.v0 + d.v_extent() * (j + 0.5) / o.height;
    }
  std::vector<Vec3> normals(n);
  displace_batch(surface, *bump, u, v, o.method, {}, normals);
  const double green = o.convention == NormalMapConvention::directx ? -1.0 : 1.0;
  for (int j = 0; j < o.height; ++j)
    for (int i = 0; i < o.width; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(o.width) +
                            static_cast<std::size_t>(i);
      const SurfaceFrame f = surface.frame(u[k], v[k]);
      const TangentFrame t = tangent_frame(surface.eval(u[k], v[k]), f.n);
      const Vec3 m(normals[k].dot(t.T), green * normals[k].dot(t.B), normals[k].dot(t.n));
      for (int c = 0; c < 3; ++c) img.at(i, j, c) = static_cast<float>(0.5 * m[c] + 0.5);
    }
  return img;
}

Vec3 decode_normal(const Eigen::Vector4d& rgb, NormalMapConvention convention) {
  Vec3 m(2 * rgb[0] - 1, 2 * rgb[1] - 1, 2 * rgb[2] - 1);
  if (convention == NormalMapConvention::directx) m.y() = -m.y();
  const double len = m.norm();
  return len > 0 ? Vec3(m / len) : Vec3::UnitZ();
}

NormalMapDisplacement::NormalMapDisplacement(Image map, NormalMapConvention convention, Wrap wrap,
                                             SurfacePtr surface)
    : convention_(convention),
      surface_(std::move(surface)),
      moments_(std::make_shared<Moments>()),
      moments_once_(std::make_shared<std::once_flag>()) {
  if (map.channels() < 3)
    throw SpecError("path", "a normal map needs 3 channels, got " + std::to_string(map.channels()));
  map_ = std::make_shared<Texture>(map);
  lookup_.sampler.wrap_s = lookup_.sampler.wrap_t = wrap;
}

NormalMapDisplacement::NormalMapDisplacement(std::shared_ptr<const Texture> map,
                                             NormalMapConvention convention,
                                             const NormalMapLookup& lookup, SurfacePtr surface)
    : map_(std::move(map)),
      convention_(convention),
      lookup_(lookup),
      surface_(std::move(surface)),
      moments_(std::make_shared<Moments>()),
      moments_once_(std::make_shared<std::once_flag>()) {
  if (!map_) throw ArgumentError("a normal map needs a texture");
  if (map_->level(0).channels() < 3)
    throw ArgumentError("a normal map needs 3 channels, got " +
                        std::to_string(map_->level(0).channels()));
  if (!(std::isfinite(lookup_.scale))) throw ArgumentError("the normal map's scale must be finite");
  if (lookup_.sampler.filter == Filter::trilinear) lookup_.sampler.filter = Filter::bilinear;
}

Vec3 NormalMapDisplacement::decoded(const Vec2& st) const {
  const Vec2 q = lookup_.transform.identity() ? st : lookup_.transform.apply(st);
  Vec3 m = decode_normal(map_->sample(q.x(), q.y(), lookup_.sampler), convention_);
  if (lookup_.scale != 1) {
    m.x() *= lookup_.scale, m.y() *= lookup_.scale;
    m.normalize();
  }
  return m;
}

BumpSample NormalMapDisplacement::in_frame(const Vec3& m, const TangentSpace& ts, const Vec3& n,
                                           const Vec3& p_u, const Vec3& p_v) {
  const Vec3 B = ts.w * ts.N.cross(ts.T);
  const Vec3 target = (m.x() * ts.T + m.y() * B + m.z() * ts.N).normalized();
  const Vec3 q = target / std::max(target.dot(n), 1e-6) - n;  // n + q ∥ n'
  const double J = p_u.cross(p_v).norm();
  const Vec3 a = n.cross(p_v) / J, b = -n.cross(p_u) / J;
  const double aa = a.dot(a), ab = a.dot(b), bb = b.dot(b), det = aa * bb - ab * ab;
  if (!(det > 0) || !std::isfinite(det)) return {0.0, 0.0, 0.0};
  return {0.0, (bb * a.dot(q) - ab * b.dot(q)) / det, (aa * b.dot(q) - ab * a.dot(q)) / det};
}

bool NormalMapDisplacement::evaluates_on(const PackedMesh& mesh) const {
  // The meshes whose faces all take the tangent-frame branch of eval: normals, UVs, tangents.
  const TriangleMesh& m = mesh.mesh();
  return !m.normals.empty() && !m.uvs.empty() && !m.corner_tangents.empty();
}

void NormalMapDisplacement::eval_mesh_chunk(const MeshChunk& c, BumpChunk& out) const {
  if (!c.H || !c.T) throw Error("a normal map on a mesh needs its normals and texture coordinates");
  for (int i = 0; i < c.n; ++i) {
    const auto lane = [&](const double(&x)[3][kChunk]) { return Vec3(x[0][i], x[1][i], x[2][i]); };
    const std::optional<TangentSpace> ts = c.mesh.tangent_space(c.face[i], c.u[i], c.v[i]);
    const Vec3 m = decoded(Vec2(c.T->st[0][i], c.T->st[1][i]));
    out.set(i, in_frame(m, *ts, lane(c.H->n), lane(c.S.p_u), lane(c.S.p_v)));
  }
}

BumpSample NormalMapDisplacement::eval(double u, double v) const {
  if (!surface_)
    throw Error("a normal map needs its surface: bind it (wrinkle::bind) before evaluating");
  const SurfaceSample s = surface_->eval(u, v);
  if (const std::optional<TangentSpace> ts = surface_->tangent_space(u, v)) {
    // A mesh: looked up at its texture coordinates and decoded in the interpolated per-corner
    // frame as Mikkelsen's pixel shader does, n' = normalize(m.x T + m.y B + m.z N) with N, T
    // and w interpolated and not renormalized, B = w (N × T). Returned as the (d_u, d_v) whose
    // first-order normal normalize(n + (d_u n × p_v − d_v n × p_u) / J) is n' exactly.
    const Vec3 n = surface_->shaded() ? surface_->shading(u, v).n : surface_->frame(u, v).n;
    return in_frame(decoded(surface_->texture_coordinates(u, v)->st), *ts, n, s.p_u, s.p_v);
  }
  const SurfaceFrame f = compute_frame(s);
  const Vec3 n = f.degenerate ? surface_->frame(u, v).n : f.n;
  const TangentFrame t = tangent_frame(s, n);
  // Domain-normalized texture coordinates, as bake_normal_map writes them (texel (i, j) at
  // u0 + (i + ½)/W · (u1 − u0)).
  const Domain d = surface_->domain();
  const Vec3 m = decoded(Vec2((u - d.u0) / d.u_extent(), (v - d.v0) / d.v_extent()));
  const double c =
      std::max(m.z(), 1e-6);  // a map normal below the tangent plane has no gradient form
  const Vec3 g = -(m.x() * t.T + m.y() * t.B) / c;
  return {0.0, g.dot(s.p_u), g.dot(s.p_v)};
}

struct NormalMapDisplacement::Moments {
  std::unique_ptr<Texture> slopes;   // (s_x, s_y, s_x², s_y²)
  std::unique_ptr<Texture> normals;  // (s_x s_y, m_x, m_y, m_z)
};

const NormalMapDisplacement::Moments& NormalMapDisplacement::moments() const {
  std::call_once(*moments_once_, [&] {
    const Image& img = map_->level(0);
    Image a(img.width(), img.height(), 4), b(img.width(), img.height(), 4);
    for (int j = 0; j < img.height(); ++j)
      for (int i = 0; i < img.width(); ++i) {
        Vec3 m = decode_normal(img.texel(i, j), convention_);
        if (lookup_.scale != 1) {
          m.x() *= lookup_.scale, m.y() *= lookup_.scale;
          m.normalize();
        }
        const double c = std::max(m.z(), 1e-6), sx = -m.x() / c, sy = -m.y() / c;
        const double va[4] = {sx, sy, sx * sx, sy * sy}, vb[4] = {sx * sy, m.x(), m.y(), m.z()};
        for (int k = 0; k < 4; ++k) {
          a.at(i, j, k) = static_cast<float>(va[k]);
          b.at(i, j, k) = static_cast<float>(vb[k]);
        }
      }
    moments_->slopes = std::make_unique<Texture>(a);
    moments_->normals = std::make_unique<Texture>(b);
  });
  return *moments_;
}

namespace {
// The mean of a texture over a footprint (∂q/∂x, ∂q/∂y): up to 16 trilinear taps along the
// long axis at the level of the short one, as GL's anisotropic filtering does. `lod` returns
// the level used (log2 of a tap's footprint in texels).
void anisotropic(const Texture& tex, const SamplerOptions& o, const Vec2& q, const Vec2& dx,
                 const Vec2& dy, Eigen::Vector4d& out, double& lod) {
  const Vec2 size(tex.level(0).width(), tex.level(0).height());
  const double lx = dx.cwiseProduct(size).norm(), ly = dy.cwiseProduct(size).norm();
  const double major = std::max(lx, ly), minor = std::min(lx, ly);
  const Vec2 axis = lx >= ly ? dx : dy;
  const int taps = minor > 0 ? static_cast<int>(std::clamp(std::ceil(major / minor), 1.0, 16.0))
                             : (major > 0 ? 16 : 1);
  lod = major > 0 ? std::log2(major / taps) : -1e9;
  out.setZero();
  for (int i = 0; i < taps; ++i) {
    const Vec2 p = q + ((i + 0.5) / taps - 0.5) * axis;
    out += tex.sample(p.x(), p.y(), o, lod);
  }
  out /= taps;
}
}  // namespace

GradientMoments NormalMapDisplacement::gradient_moments(double u, double v,
                                                        const Footprint& fp) const {
  if (!surface_)
    throw Error("a normal map needs its surface: bind it (wrinkle::bind) before evaluating");
  if (surface_->tangent_space(u, v)) return Displacement::gradient_moments(u, v, fp);
  const Moments& mo = moments();
  const SurfaceSample s = surface_->eval(u, v);
  const SurfaceFrame f = compute_frame(s);
  const TangentFrame t = tangent_frame(s, f.degenerate ? surface_->frame(u, v).n : f.n);
  const Domain d = surface_->domain();
  Vec2 q((u - d.u0) / d.u_extent(), (v - d.v0) / d.v_extent());
  const Vec2 scale(1 / d.u_extent(), 1 / d.v_extent());
  Vec2 dx = fp.ax.cwiseProduct(scale), dy = fp.ay.cwiseProduct(scale);
  if (!lookup_.transform.identity()) {
    q = lookup_.transform.apply(q);
    dx = lookup_.transform.apply_linear(dx), dy = lookup_.transform.apply_linear(dy);
  }
  SamplerOptions o = lookup_.sampler;
  o.filter = Filter::trilinear;
  Eigen::Vector4d A, B;
  double lod;
  anisotropic(*mo.slopes, o, q, dx, dy, A, lod);
  anisotropic(*mo.normals, o, q, dx, dy, B, lod);
  Eigen::Matrix2d C;  // the slopes' covariance
  C << A[2] - A[0] * A[0], B[0] - A[0] * A[1], B[0] - A[0] * A[1], A[3] - A[1] * A[1];
  // Below one texel per tap the bilinear blend of the texels' moments keeps their spread
  // (the Jensen gap of the interpolation), which a footprint that small does not see: scaled
  // by the tap's area in texels.
  if (lod < 0) C *= std::exp2(2 * lod);
  C(0, 0) = std::max(C(0, 0), 0.0), C(1, 1) = std::max(C(1, 1), 0.0);
  const double lim = std::sqrt(C(0, 0) * C(1, 1));
  C(0, 1) = C(1, 0) = std::clamp(C(0, 1), -lim, lim);
  Eigen::Matrix2d M;  // (d_u, d_v) = M (s_x, s_y): g = s_x T + s_y B, d_u = g·p_u, d_v = g·p_v
  M << t.T.dot(s.p_u), t.B.dot(s.p_u), t.T.dot(s.p_v), t.B.dot(s.p_v);
  GradientMoments r;
  r.mean = M * A.head<2>();
  r.cov = M * C * M.transpose();
  r.normal_length = std::min(1.0, B.tail<3>().norm());
  return r;
}

DisplacementPtr NormalMapDisplacement::bound_to(const SurfacePtr& surface) const {
  auto b = std::make_shared<NormalMapDisplacement>(*this);
  b->surface_ = surface;
  return b;
}

}  // namespace wrinkle::texture
