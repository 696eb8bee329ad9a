// Normal maps baked into an atlas against the exported mesh's own frame
// (include/wrinkle/texture/atlas_bake.hpp).
#include "wrinkle/texture/atlas_bake.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "../core/detail/memory.hpp"
#include "../core/detail/parallel.hpp"
#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/bump/surface_set.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/limits.hpp"
#include "wrinkle/core/math.hpp"
#include "wrinkle/core/threads.hpp"
#include "wrinkle/texture/tangents.hpp"

namespace wrinkle::texture {
namespace {

// A vertex value as a glTF file stores it: a float.
Vec3 stored(const Vec3& x) { return x.cast<float>().cast<double>(); }

// The frame a glTF renderer interpolates at barycentrics b of triangle f: the stored unit N and
// T and the sign w, weighted, none renormalized.
void interpolated_frame(const TriangleMesh& mesh, std::size_t f, const double b[3], Vec3& N,
                        Vec3& T, double& w) {
  N = T = Vec3::Zero(), w = 0;
  for (std::size_t c = 0; c < 3; ++c) {
    const auto v = static_cast<std::size_t>(mesh.triangles[f][c]);
    const Eigen::Vector4d& tc = mesh.corner_tangents[3 * f + c];
    N += b[c] * stored(mesh.normals[v].normalized());
    T += b[c] * stored(tc.head<3>().normalized());
    w += b[c] * (tc.w() < 0 ? -1.0 : 1.0);
  }
}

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
  const detail::ThreadScope scope(o.threads);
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
  // without them the texels go through in blocks of kBlock, one a thread. Each triangle is
  // listed in the bands of rows it reaches (about 8 bytes).
  constexpr std::size_t kBlock = 1 << 16;
  const auto threads = static_cast<std::size_t>(thread_count());
  check_memory(
      texels * (12 + 1) + nt * 8 + (o.keep_samples ? texels * 140 : kBlock * 140 * threads),
      "bake: a " + std::to_string(S) + " x " + std::to_string(S) + " map");
  AtlasBake r;
  r.map = Image(S, S, 3);
  r.convention = o.convention;
  std::vector<unsigned char> covered;
  detail::assign_populated(covered, texels, static_cast<unsigned char>(0));
  const double green = o.convention == NormalMapConvention::directx ? -1.0 : 1.0;
  const auto texel_index = [S](int i, int j) {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(S) + static_cast<std::size_t>(i);
  };
  // The map goes in bands of kRows rows, in parallel: each band takes the triangles that reach
  // it, in triangle order, so the first triangle owns a center on a shared edge whatever the
  // thread count, and a texel's value depends only on its triangle and its center.
  constexpr int kRows = 16;
  const int bands = (S + kRows - 1) / kRows;
  const auto corners = [&](std::size_t f, Vec2* q) {  // in texel units
    for (std::size_t k = 0; k < 3; ++k)
      q[k] = mesh.uvs[static_cast<std::size_t>(mesh.triangles[f][k])] * S;
  };
  std::vector<std::vector<std::uint32_t>> band_triangles(static_cast<std::size_t>(bands));
  for (std::size_t f = 0; f < nt; ++f) {
    Vec2 q[3];
    corners(f, q);
    const double lo = std::min({q[0].y(), q[1].y(), q[2].y()}),
                 hi = std::max({q[0].y(), q[1].y(), q[2].y()});
    if (!(lo <= hi)) continue;
    const int j0 = std::max(0, static_cast<int>(std::floor(lo - 0.5))),
              j1 = std::min(S - 1, static_cast<int>(std::ceil(hi - 0.5)));
    for (int band = j0 / kRows; band <= j1 / kRows && band < bands; ++band)
      band_triangles[static_cast<std::size_t>(band)].push_back(static_cast<std::uint32_t>(f));
  }
  struct Band {  // a band's samples, when kept
    std::vector<std::size_t> texel;
    std::vector<int> face;
    std::vector<double> u, v;
    std::vector<Vec3> normal, N, T;
    std::vector<double> w;
    std::size_t covered = 0, singular = 0;
  };
  std::vector<Band> kept(static_cast<std::size_t>(bands));
  detail::parallel_for(bands, thread_count(), [&](int band) {
    Band& out = kept[static_cast<std::size_t>(band)];
    const int row0 = band * kRows, row1 = std::min(S, row0 + kRows) - 1;
    // A block of texel centers found in the triangles: their surface points, triangle, weights.
    std::vector<int> faces;
    std::vector<double> us, vs;
    std::vector<std::size_t> tri_of, where;
    std::vector<Vec3> bary, normals;
    const auto flush = [&] {
      const std::size_t n = where.size();
      if (n == 0) return;
      normals.resize(n);
      displace_batch(surface, bump, faces, us, vs, o.method, {}, normals);
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t f = tri_of[k];
        Vec3 N, T;
        double w;
        const double b[3] = {bary[k][0], bary[k][1], bary[k][2]};
        interpolated_frame(mesh, f, b, N, T, w);
        // m = [T B N]⁻¹ n by the adjugate: its rows are B × N, N × T, T × B over the
        // determinant.
        const Vec3 B = w * N.cross(T), &target = normals[k];
        const Vec3 bn = B.cross(N), ntc = N.cross(T), tb = T.cross(B);
        const double det = T.dot(bn);
        // A frame this far from invertible (|N|, |T| ≈ 1 on any sound mesh) magnifies the
        // map's quantization beyond use: counted, for a warning.
        if (!(std::abs(det) >= kSingularFrame)) ++out.singular;
        Vec3 m = Vec3(bn.dot(target), ntc.dot(target), tb.dot(target)) / det;
        if (!m.allFinite() || m.norm() == 0) m = Vec3::UnitZ();  // a singular frame: flat
        m.normalize();
        m.y() *= green;
        const int i = static_cast<int>(where[k] % static_cast<std::size_t>(S)),
                  j = static_cast<int>(where[k] / static_cast<std::size_t>(S));
        for (int c = 0; c < 3; ++c) r.map.at(i, j, c) = static_cast<float>(0.5 * m[c] + 0.5);
        if (o.keep_samples) out.N.push_back(N), out.T.push_back(T), out.w.push_back(w);
      }
      out.covered += n;
      if (o.keep_samples) {
        out.texel.insert(out.texel.end(), where.begin(), where.end());
        out.face.insert(out.face.end(), faces.begin(), faces.end());
        out.u.insert(out.u.end(), us.begin(), us.end());
        out.v.insert(out.v.end(), vs.begin(), vs.end());
        out.normal.insert(out.normal.end(), normals.begin(), normals.end());
      }
      faces.clear(), us.clear(), vs.clear(), tri_of.clear(), where.clear(), bary.clear();
    };
    // Texel centers in each triangle (texture space).
    for (const std::uint32_t tri : band_triangles[static_cast<std::size_t>(band)]) {
      const std::size_t f = tri;
      Vec2 p[3];
      corners(f, p);
      const double area =
          (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
      if (!(std::abs(area) > 0)) continue;  // no texture area: no texel is its
      const Vec2 lo = p[0].cwiseMin(p[1]).cwiseMin(p[2]), hi = p[0].cwiseMax(p[1]).cwiseMax(p[2]);
      const int i0 = std::max(0, static_cast<int>(std::floor(lo.x() - 0.5))),
                i1 = std::min(S - 1, static_cast<int>(std::ceil(hi.x() - 0.5))),
                j0 = std::max(row0, static_cast<int>(std::floor(lo.y() - 0.5))),
                j1 = std::min(row1, static_cast<int>(std::ceil(hi.y() - 0.5)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const Vec2 c(i + 0.5, j + 0.5);
          Vec3 b;
          for (int k = 0; k < 3; ++k) {
            const Vec2 &a = p[(k + 1) % 3], &e = p[(k + 2) % 3];
            b[k] = ((e - a).x() * (c - a).y() - (e - a).y() * (c - a).x()) / area;
          }
          if (b.minCoeff() < 0) continue;
          const std::size_t x = texel_index(i, j);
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
  });
  for (Band& b : kept) {
    r.covered += b.covered, r.singular += b.singular;
    if (!o.keep_samples) continue;
    const auto append = [](auto& to, auto& from) {
      to.insert(to.end(), from.begin(), from.end());
      std::remove_reference_t<decltype(from)>().swap(from);
    };
    append(r.texel, b.texel), append(r.face, b.face), append(r.u, b.u), append(r.v, b.v);
    append(r.normal, b.normal), append(r.N, b.N), append(r.T, b.T), append(r.w, b.w);
  }
  // The gutters: each ring takes the mean of its covered 8-neighbors. A ring's texels are found
  // and filled band by band in parallel (they read only texels covered before the ring).
  const auto any_covered = [&](int i, int j) {
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj;
        if (a >= 0 && b >= 0 && a < S && b < S && covered[texel_index(a, b)]) return true;
      }
    return false;
  };
  std::vector<std::vector<std::size_t>> ring(static_cast<std::size_t>(bands));
  for (int step = 0; step < o.dilate; ++step) {
    detail::parallel_for(bands, thread_count(), [&](int band) {
      std::vector<std::size_t>& next = ring[static_cast<std::size_t>(band)];
      next.clear();
      for (int j = band * kRows; j < std::min(S, (band + 1) * kRows); ++j)
        for (int i = 0; i < S; ++i)
          if (!covered[texel_index(i, j)] && any_covered(i, j)) next.push_back(texel_index(i, j));
      for (const std::size_t x : next) {
        const int i = static_cast<int>(x % static_cast<std::size_t>(S)),
                  j = static_cast<int>(x / static_cast<std::size_t>(S));
        Vec3 sum = Vec3::Zero();
        int count = 0;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = j + dj;
            if (a < 0 || b < 0 || a >= S || b >= S || !covered[texel_index(a, b)]) continue;
            for (int c = 0; c < 3; ++c) sum[c] += r.map.at(a, b, c);
            ++count;
          }
        // The mean of unit normals' encodings, renormalized as a normal.
        Vec3 m = (2 * sum / count - Vec3::Ones());
        m = m.norm() > 0 ? Vec3(m.normalized()) : Vec3::UnitZ();
        for (int c = 0; c < 3; ++c) r.map.at(i, j, c) = static_cast<float>(0.5 * m[c] + 0.5);
      }
    });
    std::size_t filled = 0;
    for (const auto& next : ring) {
      for (const std::size_t x : next) covered[x] = 2;
      filled += next.size();
    }
    if (filled == 0) break;
    r.dilated += filled;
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
  // Order statistics by selection, not a sort: linear in the texel count.
  const auto at = [&](double q) {
    const auto k =
        std::min(d.size() - 1, static_cast<std::size_t>(q * static_cast<double>(d.size())));
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
    return d[k];
  };
  s.max = *std::max_element(d.begin(), d.end());
  s.p99 = at(0.99), s.median = at(0.5);
  return s;
}

EngineLoss engine_loss(const AtlasBake& bake, int bits) {
  const NormalMapConvention convention = bake.convention;
  if (bake.texel.empty() && bake.covered > 0)
    throw ArgumentError("engine loss: the bake kept no samples (bake with keep_samples)");
  if (bits != 8 && bits != 16) throw ArgumentError("engine loss: bits must be 8 or 16");
  const double q = bits == 8 ? 255.0 : 65535.0;
  const int S = bake.map.width();
  EngineLoss r;
  r.bits = bits;
  const std::size_t n = bake.texel.size();
  std::vector<double> angles(n);
  constexpr std::size_t kPiece = 1 << 14;
  std::vector<double> bounds((n + kPiece - 1) / kPiece, 0.0);  // the largest of each piece
  detail::parallel_pieces(n, kPiece, thread_count(), [&](std::size_t first, std::size_t last) {
    double bound = 0;
    for (std::size_t k = first; k < last; ++k) {
      const int i = static_cast<int>(bake.texel[k] % static_cast<std::size_t>(S)),
                j = static_cast<int>(bake.texel[k] / static_cast<std::size_t>(S));
      Vec3 rgb;
      for (int c = 0; c < 3; ++c)  // as write_png stores it
        rgb[c] =
            std::round(std::clamp(static_cast<double>(bake.map.at(i, j, c)), 0.0, 1.0) * q) / q;
      const Vec3 e = engine_normal(rgb, bake.N[k], bake.T[k], bake.w[k], convention);
      angles[k] = angle_between(e, bake.normal[k]) * 180 / kPi;
      Eigen::Matrix3d M;
      M << bake.T[k], bake.w[k] * bake.N[k].cross(bake.T[k]), bake.N[k];
      Vec3 m =
          2 * Vec3(bake.map.at(i, j, 0), bake.map.at(i, j, 1), bake.map.at(i, j, 2)) - Vec3::Ones();
      if (convention == NormalMapConvention::directx) m.y() = -m.y();
      // σ_max(M)² is the largest eigenvalue of MᵀM (closed form for a 3 × 3).
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(M.transpose() * M, Eigen::EigenvaluesOnly);
      const double smax = std::sqrt(std::max(0.0, eig.eigenvalues()[2]));
      const double x = std::min(1.0, smax * std::sqrt(3.0) / q / (M * m).norm());
      bound = std::max(bound, std::asin(x) * 180 / kPi);
    }
    bounds[first / kPiece] = bound;
  });
  for (const double b : bounds) r.bound = std::max(r.bound, b);
  r.angle = angle_summary(std::move(angles));
  return r;
}

NormalMethod reference_method(const SurfaceSet& surface) {
  for (const SurfacePtr& f : surface.faces)
    if (f->shaded()) return NormalMethod::first_order;
  return NormalMethod::exact;
}

EngineAsset make_engine_asset(const SurfaceSet& surface, const DisplacementPtr& bump,
                              const EngineAssetOptions& o) {
  const detail::ThreadScope scope(o.threads);
  if (o.displace && !bump) throw ArgumentError("export: displacing needs a bump");
  TessellateOptions t;
  t.resolution = o.resolution;
  if (o.displace) t.bump = bump, t.displace = true, t.method = o.map.method;
  if (o.map.size > 0) t.atlas.size = o.map.size;
  // The mesh, its corner tangents (96 bytes a triangle), parameters and MikkTSpace's working
  // set, before any of it is made.
  const TessellationSize size = tessellation_size(surface, t);
  check_memory(size.vertices * 200 + size.triangles * 100,
               "export: " + std::to_string(size.vertices) + " vertices and " +
                   std::to_string(size.triangles) + " triangles (resolution " +
                   std::to_string(o.resolution) + ")");
  EngineAsset a;
  a.tessellation = tessellate(surface, t);
  a.tessellation.mesh.corner_tangents = mikktspace_tangents(a.tessellation.mesh);
  if (o.map.size > 0)
    a.bake =
        bake_atlas(surface, bump ? bump : std::make_shared<Constant>(0.0), a.tessellation, o.map);
  return a;
}

namespace {

// A kept sample's frame, orthonormalized: N unit, T made perpendicular to it and unit.
Vec3 orthonormal_decode(const Vec3& rgb, const Vec3& N, const Vec3& T, double w,
                        NormalMapConvention convention) {
  const Vec3 n = N.normalized();
  return engine_normal(rgb, n, (T - n * n.dot(T)).normalized(), w, convention);
}

std::vector<double> degrees_between(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  std::vector<double> d(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) d[k] = angle_between(a[k], b[k]) * 180 / kPi;
  return d;
}

}  // namespace

EngineLossReport engine_loss_report(const SurfaceSet& surface, const DisplacementPtr& bump,
                                    const EngineAsset& asset, std::size_t points, unsigned seed) {
  const AtlasBake& bake = asset.bake;
  const Tessellation& t = asset.tessellation;
  const TriangleMesh& mesh = t.mesh;
  if (bake.map.empty()) throw ArgumentError("engine loss: the asset has no map");
  EngineLossReport r;
  r.texels = bake.texel.size();
  r.bits8 = engine_loss(bake, 8);
  r.bits16 = engine_loss(bake, 16);
  const int S = bake.map.width();
  const auto texel_rgb = [&](std::size_t x) {
    const int i = static_cast<int>(x % static_cast<std::size_t>(S)),
              j = static_cast<int>(x / static_cast<std::size_t>(S));
    return Vec3(bake.map.at(i, j, 0), bake.map.at(i, j, 1), bake.map.at(i, j, 2));
  };
  {  // the tangent frame
    std::vector<Vec3> n(r.texels);
    for (std::size_t k = 0; k < r.texels; ++k)
      n[k] = orthonormal_decode(texel_rgb(bake.texel[k]), bake.N[k], bake.T[k], bake.w[k],
                                bake.convention);
    r.frame = angle_summary(degrees_between(n, bake.normal));
  }
  const NormalMethod reference = reference_method(surface);
  if (bump && reference != NormalMethod::first_order) {  // the first-order normal there
    std::vector<Vec3> n(r.texels);
    displace_batch(surface, bump, bake.face, bake.u, bake.v, NormalMethod::first_order, {}, n);
    r.first_order = angle_summary(degrees_between(n, bake.normal));
  }
  // Texel interpolation: random points, uniform over the atlas (triangles by their UV area).
  std::vector<unsigned char> covered(static_cast<std::size_t>(S) * static_cast<std::size_t>(S));
  for (const std::size_t x : bake.texel) covered[x] = 1;
  const std::size_t nt = mesh.triangles.size();
  std::vector<double> area(nt);
  double total = 0;
  for (std::size_t f = 0; f < nt; ++f) {
    const Vec2 &a = mesh.uvs[static_cast<std::size_t>(mesh.triangles[f][0])],
               &b = mesh.uvs[static_cast<std::size_t>(mesh.triangles[f][1])],
               &c = mesh.uvs[static_cast<std::size_t>(mesh.triangles[f][2])];
    total += std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    area[f] = total;
  }
  if (!(total > 0) || points == 0) return r;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<int> faces;
  std::vector<double> us, vs;
  std::vector<Vec3> decoded;
  for (std::size_t tries = 0; faces.size() < points && tries < 8 * points; ++tries) {
    const auto f = static_cast<std::size_t>(std::min<std::ptrdiff_t>(
        std::upper_bound(area.begin(), area.end(), unit(rng) * total) - area.begin(),
        static_cast<std::ptrdiff_t>(nt - 1)));
    const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
    const double b[3] = {1 - r1, r1 * (1 - r2), r1 * r2};
    Vec2 uv = Vec2::Zero(), param = Vec2::Zero();
    for (std::size_t c = 0; c < 3; ++c) {
      uv += b[c] * mesh.uvs[static_cast<std::size_t>(mesh.triangles[f][c])];
      param += b[c] * t.corner_parameter[f][c];
    }
    Vec3 N, T;
    double w;
    interpolated_frame(mesh, f, b, N, T, w);
    // GL's bilinear lookup: the four centers around uv · S − ½, all covered.
    const double x = uv.x() * S - 0.5, y = uv.y() * S - 0.5;
    const int i0 = static_cast<int>(std::floor(x)), j0 = static_cast<int>(std::floor(y));
    if (i0 < 0 || j0 < 0 || i0 + 1 >= S || j0 + 1 >= S) continue;
    const auto at = [&](int i, int j) {
      return static_cast<std::size_t>(j) * static_cast<std::size_t>(S) +
             static_cast<std::size_t>(i);
    };
    if (!covered[at(i0, j0)] || !covered[at(i0 + 1, j0)] || !covered[at(i0, j0 + 1)] ||
        !covered[at(i0 + 1, j0 + 1)])
      continue;
    const double a = x - i0, c = y - j0;
    const Vec3 rgb =
        (1 - a) * (1 - c) * texel_rgb(at(i0, j0)) + a * (1 - c) * texel_rgb(at(i0 + 1, j0)) +
        (1 - a) * c * texel_rgb(at(i0, j0 + 1)) + a * c * texel_rgb(at(i0 + 1, j0 + 1));
    const int face = t.triangle_face[f];
    param = surface.clamp_to_face(face, param);
    faces.push_back(face), us.push_back(param.x()), vs.push_back(param.y());
    decoded.push_back(engine_normal(rgb, N, T, w, bake.convention));
  }
  std::vector<Vec3> exact(faces.size());
  displace_batch(surface, bump ? bump : std::make_shared<Constant>(0.0), faces, us, vs, reference,
                 {}, exact);
  r.interpolation = angle_summary(degrees_between(decoded, exact));
  return r;
}

}  // namespace wrinkle::texture
