#include "wrinkle/bump/surface_set.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "../core/detail/parallel.hpp"
#include "detail/batch.hpp"
#include "wrinkle/bump/texture_space.hpp"
#include "wrinkle/core/error.hpp"

namespace wrinkle::bump {

const Surface& SurfaceSet::face(int f) const {
  if (f < 0 || f >= face_count())
    throw IndexError("face " + std::to_string(f) + " out of range (the surface has " +
                     std::to_string(face_count()) + (face_count() == 1 ? " face)" : " faces)"));
  return *faces[static_cast<std::size_t>(f)];
}

DisplacementPtr SurfaceSet::bump_for_face(const DisplacementPtr& bump, int f) const {
  // Surface-dependent bumps (solid textures) bind to the face; they are spatial, so the
  // texture-space option applies only to bumps that need no binding.
  const DisplacementPtr bound = bump->bound_to(faces[static_cast<std::size_t>(f)]);
  if (bound) return bound;
  if (!bump_in_uv_space) return bump;
  return std::make_shared<TextureSpaceDisplacement>(bump, faces[static_cast<std::size_t>(f)]);
}

bool SurfaceSet::triangular(int f) const { return face(f).triangular(); }

FaceDomain SurfaceSet::face_domain(int f) const {
  // A mesh's faces are all the unit triangle.
  if (mesh && f >= 0 && f < face_count()) return {Domain{}, true};
  const Surface& s = face(f);
  return {s.domain(), s.triangular()};
}

Vec2 SurfaceSet::clamp_to_face(int f, Vec2 uv) const { return face_domain(f).clamp(uv); }

SurfaceSet mesh_surface_set(TriangleMesh mesh, const std::string& name, bool bump_in_uv_space) {
  normalize_vertex_normals(mesh);
  auto shared = std::make_shared<const TriangleMesh>(std::move(mesh));
  SurfaceSet s;
  s.faces = mesh_faces(shared, name);  // validates; the normals are unit, so no copy is made
  s.packed = std::make_shared<const PackedMesh>(shared);
  s.mesh = std::move(shared);
  s.bump_in_uv_space = bump_in_uv_space;
  return s;
}

SurfaceSet single_face(SurfacePtr surface) {
  SurfaceSet s;
  s.faces.push_back(std::move(surface));
  return s;
}

namespace {

// Calls fn(face, first, count) for each run of equal faces.
template <class Fn>
void for_each_run(const SurfaceSet& s, std::span<const int> faces, std::size_t n, Fn fn) {
  if (faces.empty()) {
    if (s.face_count() != 1)
      throw ArgumentError("this surface has " + std::to_string(s.face_count()) +
                          " faces: every point needs a face index");
    fn(0, std::size_t{0}, n);
    return;
  }
  if (faces.size() != n) throw ArgumentError("faces, u and v must have one size");
  std::size_t start = 0;
  while (start < n) {
    std::size_t end = start + 1;
    while (end < n && faces[end] == faces[start]) ++end;
    s.face(faces[start]);  // validates the index
    fn(faces[start], start, end - start);
    start = end;
  }
}

bool inside(const SurfaceSet& s, int f, double u, double v) {
  return !s.faces[static_cast<std::size_t>(f)]->triangular() || u + v <= 1.0;
}

// A mesh's points in chunks of any faces (PackedMesh): one call per 64 points instead of
// one per run of equal faces, which on a mesh of small triangles (a rendered tile's fragments)
// is a run of a few points. Taken when the bump needs no per-face binding.
void displace_mesh(const SurfaceSet& s, const DisplacementPtr& bump, std::span<const int> faces,
                   std::span<const double> u, std::span<const double> v, NormalMethod method,
                   std::span<Vec3> points, std::span<Vec3> normals, PointMode mode) {
  const PackedMesh& packed = *s.packed;
  const TriangleMesh& m = packed.mesh();
  const bool shaded = !m.normals.empty(), uv = s.bump_in_uv_space;
  batch::check_finite(u, v, "displace_batch");
  const int count = s.face_count();
  for (const int f : faces)
    if (f < 0 || f >= count) s.face(f);  // throws IndexError naming it
  // A bump that evaluates on the mesh itself (a normal map) does its own texture lookups.
  const bool on_mesh = bump->evaluates_on(packed);
  const bool textured = (uv || on_mesh) && !m.uvs.empty();
  batch::displace_chunks(
      u.size(), shaded, method, mode, points, normals,
      [&](std::size_t start, int n, SampleChunk& S, ShadingChunk& H, BumpChunk& B) {
        TextureChunk T;  // per call: chunks run on several threads
        const double *uc = u.data() + start, *vc = v.data() + start;
        packed.eval_chunk(faces.data() + start, uc, vc, n, S, &H, textured ? &T : nullptr);
        if (method == NormalMethod::none) return;
        if (on_mesh)
          return bump->eval_mesh_chunk({packed, faces.data() + start, uc, vc, n, S,
                                        shaded ? &H : nullptr, textured ? &T : nullptr},
                                       B);
        if (!uv) return bump->eval_chunk(uc, vc, n, B);
        // then the chain rule, as TextureSpaceDisplacement does it
        bump->eval_chunk(T.st[0], T.st[1], n, B);
        for (int i = 0; i < n; ++i) {
          const double hs = B.d_u[i], ht = B.d_v[i];
          B.d_u[i] = hs * T.st_u[0][i] + ht * T.st_u[1][i];
          B.d_v[i] = hs * T.st_v[0][i] + ht * T.st_v[1][i];
        }
      },
      [&](std::size_t k) {
        const int f = faces[k];
        return displaced_normal(s.face(f), *s.bump_for_face(bump, f), u[k], v[k], method);
      },
      [&](std::size_t k, bool surface_points) {
        const int f = faces[k];
        return surface_points ? s.face(f).eval(u[k], v[k]).p
                              : displaced_point(s.face(f), *s.bump_for_face(bump, f), u[k], v[k]);
      });
}

// Whether displace_batch takes a mesh's chunks of mixed faces (displace_mesh).
bool takes_mesh_path(const SurfaceSet& s, const DisplacementPtr& bump, std::span<const int> faces,
                     std::size_t count) {
  return s.packed && s.faces.size() == s.packed->mesh().triangles.size() && faces.size() == count &&
         !faces.empty() &&
         (bump->evaluates_on(*s.packed) ||
          ((!s.bump_in_uv_space || !s.packed->mesh().uvs.empty()) && !bump->bound_to(s.faces[0])));
}

}  // namespace

void displace_batch(const SurfaceSet& s, const DisplacementPtr& bump, std::span<const int> faces,
                    std::span<const double> u, std::span<const double> v, NormalMethod method,
                    std::span<Vec3> points, std::span<Vec3> normals, PointMode mode,
                    const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  if (u.size() != v.size()) throw ArgumentError("u and v must have one size");
  if (takes_mesh_path(s, bump, faces, u.size()))
    return displace_mesh(s, bump, faces, u, v, method, points, normals, mode);
  // Several runs: checked whole first, so that a refused value is named by its index in u and
  // v, not in its run (one run's own check names it so).
  if (!faces.empty()) batch::check_finite(u, v, "displace_batch");
  for_each_run(s, faces, u.size(), [&](int f, std::size_t first, std::size_t count) {
    displace_batch(s.face(f), *s.bump_for_face(bump, f), u.subspan(first, count),
                   v.subspan(first, count), method,
                   points.empty() ? points : points.subspan(first, count),
                   normals.empty() ? normals : normals.subspan(first, count), mode);
  });
}

void normal_spread_batch(const SurfaceSet& s, const DisplacementPtr& bump,
                         std::span<const int> faces, std::span<const double> u,
                         std::span<const double> v, std::span<const Footprint> footprints,
                         std::span<const Vec3> normals, bool curvature, std::span<NormalSpread> out,
                         const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  if (u.size() != v.size() || u.size() != footprints.size() || u.size() != normals.size() ||
      u.size() != out.size())
    throw ArgumentError("u, v, footprints, normals and out must have one size");
  if (!faces.empty()) batch::check_finite(u, v, "normal_spread_batch");  // as displace_batch's
  for_each_run(s, faces, u.size(), [&](int f, std::size_t first, std::size_t count) {
    normal_spread_batch(s.face(f), *s.bump_for_face(bump, f), u.subspan(first, count),
                        v.subspan(first, count), footprints.subspan(first, count),
                        normals.subspan(first, count), curvature, out.subspan(first, count));
  });
}

void displace_spread_batch(const SurfaceSet& s, const DisplacementPtr& bump,
                           std::span<const int> faces, std::span<const double> u,
                           std::span<const double> v, NormalMethod method,
                           std::span<const Footprint> footprints, bool curvature,
                           std::span<Vec3> points, std::span<Vec3> normals,
                           std::span<NormalSpread> spreads, PointMode mode,
                           const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  if (u.size() != v.size() || u.size() != footprints.size() || u.size() != normals.size() ||
      u.size() != spreads.size() || (!points.empty() && points.size() != u.size()))
    throw ArgumentError("u, v, footprints, points, normals and spreads must have one size");
  // A mesh's chunks of mixed faces have no per-face moments: the two passes.
  if (takes_mesh_path(s, bump, faces, u.size())) {
    displace_batch(s, bump, faces, u, v, method, points, normals, mode);
    return normal_spread_batch(s, bump, faces, u, v, footprints, normals, curvature, spreads);
  }
  for_each_run(s, faces, u.size(), [&](int f, std::size_t first, std::size_t count) {
    displace_spread_batch(s.face(f), *s.bump_for_face(bump, f), u.subspan(first, count),
                          v.subspan(first, count), method, footprints.subspan(first, count),
                          curvature, points.empty() ? points : points.subspan(first, count),
                          normals.subspan(first, count), spreads.subspan(first, count), mode);
  });
}

void displace_spread_batch(const SurfaceSet& s, const DisplacementPtr& bump,
                           std::span<const int> faces, std::span<const double> u,
                           std::span<const double> v, NormalMethod method,
                           std::span<const Footprint> footprints, bool curvature,
                           std::span<Vec3> points, std::span<Vec3> means,
                           const NormalSpreadArrays& spreads, PointMode mode,
                           const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  if (u.size() != v.size() || u.size() != footprints.size() || u.size() != means.size() ||
      (!points.empty() && points.size() != u.size()))
    throw ArgumentError("u, v, footprints, points and means must have one size");
  for (double* p : spreads.cov)
    if (!p && !u.empty()) throw ArgumentError("displace_spread_batch: a covariance array is null");
  if (!spreads.length && !u.empty())
    throw ArgumentError("displace_spread_batch: the length array is null");
  if (!faces.empty()) batch::check_finite(u, v, "displace_spread_batch");  // as displace_batch's
  if (takes_mesh_path(s, bump, faces, u.size())) {  // the two passes, then the arrays
    std::vector<NormalSpread> r(u.size());
    displace_spread_batch(s, bump, faces, u, v, method, footprints, curvature, points, means, r,
                          mode);
    for (std::size_t k = 0; k < r.size(); ++k) {
      means[k] = r[k].mean;
      for (std::size_t j = 0; j < 6; ++j) spreads.cov[j][k] = r[k].cov[j];
      spreads.length[k] = r[k].length;
    }
    return;
  }
  for_each_run(s, faces, u.size(), [&](int f, std::size_t first, std::size_t count) {
    NormalSpreadArrays run = spreads;
    for (double*& p : run.cov) p += first;
    run.length += first;
    displace_spread_batch(s.face(f), *s.bump_for_face(bump, f), u.subspan(first, count),
                          v.subspan(first, count), method, footprints.subspan(first, count),
                          curvature, points.empty() ? points : points.subspan(first, count),
                          means.subspan(first, count), run, mode);
  });
}

void first_order_error_bound_batch(const SurfaceSet& s, const DisplacementPtr& bump,
                                   std::span<const int> faces, std::span<const double> u,
                                   std::span<const double> v, std::span<double> out,
                                   const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  if (u.size() != v.size() || u.size() != out.size())
    throw ArgumentError("u, v and out must have one size");
  if (!faces.empty()) batch::check_finite(u, v, "first_order_error_bound_batch");
  for_each_run(s, faces, u.size(), [&](int f, std::size_t first, std::size_t count) {
    first_order_error_bound_batch(s.face(f), *s.bump_for_face(bump, f), u.subspan(first, count),
                                  v.subspan(first, count), out.subspan(first, count));
  });
}

AccuracyReport accuracy_study(const SurfaceSet& s, const DisplacementPtr& bump, int grid,
                              const BatchSettings& settings) {
  const detail::ThreadScope scope(settings.threads);
  if (grid < 2) throw ArgumentError("accuracy_study: grid must be at least 2");
  std::vector<int> faces;
  std::vector<double> u, v;
  for (int f = 0; f < s.face_count(); ++f) {
    const Domain d = s.face(f).domain();
    for (int j = 0; j < grid; ++j)
      for (int i = 0; i < grid; ++i) {
        const double uu = d.u0 + (i + 0.5) / grid * d.u_extent(),
                     vv = d.v0 + (j + 0.5) / grid * d.v_extent();
        if (!inside(s, f, uu, vv)) continue;
        faces.push_back(f), u.push_back(uu), v.push_back(vv);
      }
  }
  AccuracyReport r = accuracy_study(
      u.size(), bump,
      [&](const DisplacementPtr& b, NormalMethod m, std::span<Vec3> out) {
        displace_batch(s, b, faces, u, v, m, {}, out);
      },
      [&](const DisplacementPtr& b, std::span<double> out) {
        first_order_error_bound_batch(s, b, faces, u, v, out);
      });
  r.grid = grid;
  return r;
}

}  // namespace wrinkle::bump
