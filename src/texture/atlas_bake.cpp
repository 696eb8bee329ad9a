// Normal maps baked into an atlas against the exported mesh's own frame
// (include/wrinkle/texture/atlas_bake.hpp).
#include "wrinkle/texture/atlas_bake.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "wrinkle/bump/surface_set.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/limits.hpp"
#include "wrinkle/core/math.hpp"

namespace wrinkle::texture {
namespace {

// A vertex value as a glTF file stores it: a float.
Vec3 stored(const Vec3& x) { return x.cast<float>().cast<double>(); }

}  // namespace

Vec3 engine_normal(const Vec3& rgb, const Vec3& N, const Vec3& T, double w,
                   NormalMapConvention convention) {
  Vec3 m = 2 * rgb - Vec3::Ones();
  if (convention == NormalMapConvention::directx) m.y() = -m.y();
  const Vec3 B = w * N.cross(T);
  return (m.x() * T + m.y() * B + m.z() * N).normalized();
}

AtlasBake bake_atlas(const SurfaceSet& surface, const DisplacementPtr& bump, const Tessellation& t,
                     const AtlasBakeOptions& o) {
  const TriangleMesh& mesh = t.mesh;
  const std::size_t nt = mesh.triangles.size();
  if (o.size < 16 || o.size > 16384)
    throw ArgumentError("bake: the map size must be from 16 to 16384 texels, got " +
                        std::to_string(o.size));
  if (o.dilate < 4) throw ArgumentError("bake: at least 4 rings of gutter must be dilated");
  if (nt == 0) throw ArgumentError("bake: the mesh has no triangles");
  if (mesh.normals.size() != mesh.positions.size() || mesh.uvs.size() != mesh.positions.size() ||
      mesh.corner_tangents.size() != 3 * nt || t.triangle_face.size() != nt ||
      t.corner_parameter.size() != nt)
    throw ArgumentError(
        "bake: the mesh needs normals, texture coordinates, corner tangents and its triangles' "
        "faces and parameters (tessellate, then mikktspace_tangents)");
  if (!bump) throw ArgumentError("bake: no bump");
  const int S = o.size;
  const std::size_t texels = static_cast<std::size_t>(S) * static_cast<std::size_t>(S);
  // The map (floats) and the coverage, plus the samples when kept (about 140 bytes a texel);
  // without them the texels go through in blocks of kBlock.
  constexpr std::size_t kBlock = 1 << 16;
  check_memory(texels * (12 + 1) + (o.keep_samples ? texels * 140 : kBlock * 140),
               "bake: a " + std::to_string(S) + " x " + std::to_string(S) + " map");
  AtlasBake r;
  r.map = Image(S, S, 3);
  std::vector<unsigned char> covered(texels, 0);
  const double green = o.convention == NormalMapConvention::directx ? -1.0 : 1.0;
  // A block of texel centers found in the triangles: their surface points, triangle and weights.
  std::vector<int> faces;
  std::vector<double> us, vs;
  std::vector<std::size_t> tri_of, where;
  std::vector<Vec3> bary, normals;
  const auto flush = [&] {
    const std::size_t n = where.size();
    normals.resize(n);
    displace_batch(surface, bump, faces, us, vs, o.method, {}, normals);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t f = tri_of[k];
      Vec3 N = Vec3::Zero(), T = Vec3::Zero();
      double w = 0;
      for (std::size_t c = 0; c < 3; ++c) {
        const double b = bary[k][static_cast<Eigen::Index>(c)];
        const auto v = static_cast<std::size_t>(mesh.triangles[f][c]);
        const Eigen::Vector4d& tc = mesh.corner_tangents[3 * f + c];
        N += b * stored(mesh.normals[v].normalized());
        T += b * stored(tc.head<3>().normalized());
        w += b * (tc.w() < 0 ? -1.0 : 1.0);
      }
      // m = [T B N]⁻¹ n by the adjugate: its rows are B × N, N × T, T × B over the determinant.
      const Vec3 B = w * N.cross(T), &target = normals[k];
      const Vec3 bn = B.cross(N), ntc = N.cross(T), tb = T.cross(B);
      Vec3 m = Vec3(bn.dot(target), ntc.dot(target), tb.dot(target)) / T.dot(bn);
      if (!m.allFinite() || m.norm() == 0) m = Vec3::UnitZ();  // a singular frame: flat
      m.normalize();
      m.y() *= green;
      const int i = static_cast<int>(where[k] % static_cast<std::size_t>(S)),
                j = static_cast<int>(where[k] / static_cast<std::size_t>(S));
      for (int c = 0; c < 3; ++c) r.map.at(i, j, c) = static_cast<float>(0.5 * m[c] + 0.5);
      if (o.keep_samples) r.N.push_back(N), r.T.push_back(T), r.w.push_back(w);
    }
    r.covered += n;
    if (o.keep_samples) {
      r.texel.insert(r.texel.end(), where.begin(), where.end());
      r.face.insert(r.face.end(), faces.begin(), faces.end());
      r.u.insert(r.u.end(), us.begin(), us.end());
      r.v.insert(r.v.end(), vs.begin(), vs.end());
      r.normal.insert(r.normal.end(), normals.begin(), normals.end());
    }
    faces.clear(), us.clear(), vs.clear(), tri_of.clear(), where.clear(), bary.clear();
  };
  // Texel centers in each triangle (texture space), in triangle order: the first triangle owns
  // a center on a shared edge.
  for (std::size_t f = 0; f < nt; ++f) {
    const auto& tri = mesh.triangles[f];
    Vec2 q[3];
    for (int k = 0; k < 3; ++k)
      q[k] = mesh.uvs[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])] * S;
    const double area =
        (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
    if (!(std::abs(area) > 0)) continue;  // no texture area: no texel is its
    const Vec2 lo = q[0].cwiseMin(q[1]).cwiseMin(q[2]), hi = q[0].cwiseMax(q[1]).cwiseMax(q[2]);
    const int i0 = std::max(0, static_cast<int>(std::floor(lo.x() - 0.5))),
              i1 = std::min(S - 1, static_cast<int>(std::ceil(hi.x() - 0.5))),
              j0 = std::max(0, static_cast<int>(std::floor(lo.y() - 0.5))),
              j1 = std::min(S - 1, static_cast<int>(std::ceil(hi.y() - 0.5)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec2 p(i + 0.5, j + 0.5);
        Vec3 b;
        for (int k = 0; k < 3; ++k) {
          const Vec2 &a = q[(k + 1) % 3], &c = q[(k + 2) % 3];
          b[k] = ((c - a).x() * (p - a).y() - (c - a).y() * (p - a).x()) / area;
        }
        if (b.minCoeff() < 0) continue;
        const std::size_t x =
            static_cast<std::size_t>(j) * static_cast<std::size_t>(S) + static_cast<std::size_t>(i);
        if (covered[x]) continue;
        covered[x] = 1;
        b /= b.sum();
        Vec2 uv = Vec2::Zero();
        for (std::size_t k = 0; k < 3; ++k)
          uv += b[static_cast<Eigen::Index>(k)] * t.corner_parameter[f][k];
        const int face = t.triangle_face[f];
        uv = surface.clamp_to_face(face, uv);
        faces.push_back(face), us.push_back(uv.x()), vs.push_back(uv.y());
        tri_of.push_back(f), bary.push_back(b), where.push_back(x);
      }
    if (where.size() >= kBlock) flush();
  }
  flush();
  // The gutters: each ring takes the mean of its covered 8-neighbors.
  for (int ring = 0; ring < o.dilate; ++ring) {
    std::vector<std::size_t> next;
    for (int j = 0; j < S; ++j)
      for (int i = 0; i < S; ++i) {
        const std::size_t x =
            static_cast<std::size_t>(j) * static_cast<std::size_t>(S) + static_cast<std::size_t>(i);
        if (covered[x]) continue;
        bool any = false;
        for (int dj = -1; dj <= 1 && !any; ++dj)
          for (int di = -1; di <= 1 && !any; ++di) {
            const int a = i + di, b = j + dj;
            any = a >= 0 && b >= 0 && a < S && b < S &&
                  covered[static_cast<std::size_t>(b) * static_cast<std::size_t>(S) +
                          static_cast<std::size_t>(a)];
          }
        if (any) next.push_back(x);
      }
    if (next.empty()) break;
    for (const std::size_t x : next) {
      const int i = static_cast<int>(x % static_cast<std::size_t>(S)),
                j = static_cast<int>(x / static_cast<std::size_t>(S));
      Vec3 sum = Vec3::Zero();
      int count = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int a = i + di, b = j + dj;
          if (a < 0 || b < 0 || a >= S || b >= S) continue;
          if (!covered[static_cast<std::size_t>(b) * static_cast<std::size_t>(S) +
                       static_cast<std::size_t>(a)])
            continue;
          for (int c = 0; c < 3; ++c) sum[c] += r.map.at(a, b, c);
          ++count;
        }
      // The mean of unit normals' encodings, renormalized as a normal.
      Vec3 m = (2 * sum / count - Vec3::Ones());
      m = m.norm() > 0 ? Vec3(m.normalized()) : Vec3::UnitZ();
      for (int c = 0; c < 3; ++c) r.map.at(i, j, c) = static_cast<float>(0.5 * m[c] + 0.5);
    }
    for (const std::size_t x : next) covered[x] = 2;
    r.dilated += next.size();
  }
  for (std::size_t x = 0; x < texels; ++x)
    if (!covered[x]) {
      const int i = static_cast<int>(x % static_cast<std::size_t>(S)),
                j = static_cast<int>(x / static_cast<std::size_t>(S));
      r.map.at(i, j, 0) = r.map.at(i, j, 1) = 0.5f, r.map.at(i, j, 2) = 1.0f;
    }
  return r;
}

AngleSummary angle_summary(std::vector<double> d) {
  AngleSummary s;
  s.count = d.size();
  if (d.empty()) return s;
  std::sort(d.begin(), d.end());
  const auto at = [&](double q) {
    return d[std::min(d.size() - 1, static_cast<std::size_t>(q * static_cast<double>(d.size())))];
  };
  s.max = d.back(), s.median = at(0.5), s.p99 = at(0.99);
  return s;
}

EngineLoss engine_loss(const AtlasBake& bake, int bits, NormalMapConvention convention) {
  if (bits != 8 && bits != 16) throw ArgumentError("engine loss: bits must be 8 or 16");
  const double q = bits == 8 ? 255.0 : 65535.0;
  const int S = bake.map.width();
  EngineLoss r;
  r.bits = bits;
  std::vector<double> angles(bake.texel.size());
  for (std::size_t k = 0; k < bake.texel.size(); ++k) {
    const int i = static_cast<int>(bake.texel[k] % static_cast<std::size_t>(S)),
              j = static_cast<int>(bake.texel[k] / static_cast<std::size_t>(S));
    Vec3 rgb;
    for (int c = 0; c < 3; ++c)  // as write_png stores it
      rgb[c] = std::round(std::clamp(static_cast<double>(bake.map.at(i, j, c)), 0.0, 1.0) * q) / q;
    const Vec3 n = engine_normal(rgb, bake.N[k], bake.T[k], bake.w[k], convention);
    angles[k] = angle_between(n, bake.normal[k]) * 180 / kPi;
    Eigen::Matrix3d M;
    M << bake.T[k], bake.w[k] * bake.N[k].cross(bake.T[k]), bake.N[k];
    Vec3 m =
        2 * Vec3(bake.map.at(i, j, 0), bake.map.at(i, j, 1), bake.map.at(i, j, 2)) - Vec3::Ones();
    if (convention == NormalMapConvention::directx) m.y() = -m.y();
    const double smax = Eigen::JacobiSVD<Eigen::Matrix3d>(M).singularValues()[0];
    const double x = std::min(1.0, smax * std::sqrt(3.0) / q / (M * m).norm());
    r.bound = std::max(r.bound, std::asin(x) * 180 / kPi);
  }
  r.angle = angle_summary(std::move(angles));
  return r;
}

}  // namespace wrinkle::texture
