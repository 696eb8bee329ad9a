// Subdivision limit surfaces with OpenSubdiv Far (3.5), double precision throughout:
// TopologyRefinerFactory → RefineAdaptive → PatchTableFactory → PrimvarRefiner interpolation
// and local-point stencils → PatchMap + PtexIndices → per query FindPatch + EvaluateBasis.
// Quirk corrections: include/wrinkle/surface/subdivision.hpp.
#include "wrinkle/surface/subdivision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/ptexIndices.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include "../core/detail/parallel.hpp"
#include "../core/detail/simd.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/limits.hpp"

namespace wrinkle::surface {

using namespace OpenSubdiv;

namespace {

// Primvar types with the interface Far's interpolation expects.
template <int D>
struct Primvar {
  double x[D];
  void Clear(void* = nullptr) {
    for (double& c : x) c = 0;
  }
  void AddWithWeight(const Primvar& s, double w) {
    for (int k = 0; k < D; ++k) x[k] += w * s.x[k];
  }
};

}  // namespace

struct SubdivisionSurface::Impl {
  SubdivisionOptions options;
  std::string name;
  std::unique_ptr<Far::TopologyRefiner> refiner;
  std::unique_ptr<Far::PatchTable> patches;
  std::unique_ptr<Far::PatchMap> map;
  std::vector<Primvar<3>> points;           // refined vertices, then local points
  std::vector<Primvar<2>> uvs;              // refined face-varying values, then local points
  std::vector<unsigned char> ngon_subface;  // per ptex face: part of an n-gon (n ≠ 4)?
  bool has_uvs = false;
  int faces = 0;

  const Far::PatchTable::PatchHandle& find(int face, double u, double v) const {
    if (face < 0 || face >= faces)
      throw IndexError(name + ": face " + std::to_string(face) + " out of range (0 … " +
                       std::to_string(faces - 1) + ")");
    const Far::PatchTable::PatchHandle* h = map->FindPatch(face, u, v);
    if (!h) throw IndexError(name + ": no patch at face " + std::to_string(face));
    return *h;
  }
  SurfaceSample eval(int face, double u, double v) const;
  UVSample uv(int face, double u, double v) const;
};

std::size_t subdivision_memory_estimate(const ControlMesh& mesh,
                                        const SubdivisionOptions& options) {
  const bool loop = options.scheme == SubdivisionScheme::loop;
  const double level = std::clamp(options.level, 1, 10);
  std::vector<int> incident(mesh.positions.size(), 0);
  // `squares`: the patches around a vertex of valence v (an n-gon becomes one of valence n)
  // hold stencils of O(v) points each, O(v²) in all: 220-340 MB at v = 1024, measured for a
  // 1024-gon at level 1 and a vertex in 1024 quads at level 10.
  double irregular = 0, squares = 0;
  for (std::size_t f = 0, offset = 0; f < mesh.face_sizes.size();
       offset += static_cast<std::size_t>(mesh.face_sizes[f]), ++f) {
    const int n = mesh.face_sizes[f];
    if (!loop && n != 4) irregular += n, squares += static_cast<double>(n) * n;
    for (int k = 0; k < n && offset + static_cast<std::size_t>(k) < mesh.face_vertices.size();
         ++k) {
      const int v = mesh.face_vertices[offset + static_cast<std::size_t>(k)];
      if (v >= 0 && static_cast<std::size_t>(v) < incident.size())
        ++incident[static_cast<std::size_t>(v)];
    }
  }
  // Regular: 4 faces around an interior vertex (6 for Loop), 2 on a boundary (3 for Loop).
  const int interior = loop ? 6 : 4, boundary = loop ? 3 : 2;
  for (const int c : incident)
    if (c != 0 && c != interior && c != boundary)
      irregular += 1, squares += static_cast<double>(c) * c;
  irregular += static_cast<double>(mesh.corners.size());
  double creases = 0;
  for (const Crease& c : mesh.creases) {
    if (c.sharpness >= 10) {
      irregular += 2;  // infinitely sharp: an irregular feature at each end, no refinement along it
    } else if (c.sharpness > 0) {
      creases += std::exp2(std::min(level, std::ceil(c.sharpness)));
    }
  }
  const double bytes = 4e6 + 1.5e3 * static_cast<double>(mesh.face_sizes.size()) +
                       10e3 * irregular * level + 6e3 * creases + 400 * squares;
  return static_cast<std::size_t>(std::min(bytes, 1e18));
}

SubdivisionSurface::SubdivisionSurface(const ControlMesh& mesh, const SubdivisionOptions& options,
                                       std::string name)
    : impl_(std::make_shared<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.name = std::move(name);
  if (options.level < 1 || options.level > 10)
    throw SpecError("level",
                    "must be a whole number from 1 to 10, got " + std::to_string(options.level));
  validate_control_mesh(mesh, m.name);
  try {
    char what[200];
    std::snprintf(what, sizeof what, ": the level-%d limit surface of %d faces", options.level,
                  mesh.face_count());
    check_memory(subdivision_memory_estimate(mesh, options), m.name + what);
  } catch (const MeshError&) {
    throw;
  } catch (const Error& e) {
    throw MeshError(e.what());
  }
  const bool loop = options.scheme == SubdivisionScheme::loop;
  if (loop)
    for (int f = 0; f < mesh.face_count(); ++f)
      if (mesh.face_sizes[static_cast<std::size_t>(f)] != 3)
        throw MeshError(m.name + ": face " + std::to_string(f) + " has " +
                        std::to_string(mesh.face_sizes[static_cast<std::size_t>(f)]) +
                        " vertices; the Loop scheme takes triangles only");

  Far::TopologyDescriptor desc;
  desc.numVertices = mesh.vertex_count();
  desc.numFaces = mesh.face_count();
  desc.numVertsPerFace = mesh.face_sizes.data();
  desc.vertIndicesPerFace = mesh.face_vertices.data();
  std::vector<int> crease_pairs;
  std::vector<float> crease_weights, corner_weights;
  std::vector<int> corner_vertices;
  for (const Crease& c : mesh.creases) {
    crease_pairs.push_back(c.v0), crease_pairs.push_back(c.v1);
    crease_weights.push_back(static_cast<float>(c.sharpness));
  }
  for (const Corner& c : mesh.corners) {
    corner_vertices.push_back(c.vertex);
    corner_weights.push_back(static_cast<float>(c.sharpness));
  }
  desc.numCreases = static_cast<int>(mesh.creases.size());
  desc.creaseVertexIndexPairs = crease_pairs.data();
  desc.creaseWeights = crease_weights.data();
  desc.numCorners = static_cast<int>(mesh.corners.size());
  desc.cornerVertexIndices = corner_vertices.data();
  desc.cornerWeights = corner_weights.data();
  Far::TopologyDescriptor::FVarChannel channel;
  m.has_uvs = mesh.has_uvs();
  if (m.has_uvs) {
    channel.numValues = static_cast<int>(mesh.uvs.size());
    channel.valueIndices = mesh.face_uvs.data();
    desc.numFVarChannels = 1;
    desc.fvarChannels = &channel;
  }

  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(options.boundary == BoundaryInterpolation::edge_only
                                      ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                      : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  sdc.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_CORNERS_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  m.refiner.reset(
      Factory::Create(desc, Factory::Options(loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK, sdc)));
  if (!m.refiner) throw MeshError(m.name + ": OpenSubdiv rejected the topology");

  Far::PatchTableFactory::Options po(options.level);
  po.SetPatchPrecision<double>();
  po.SetFVarPatchPrecision<double>();
  po.useInfSharpPatch = true;
  po.generateLegacySharpCornerPatches = false;
  po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  po.generateFVarTables = m.has_uvs;
  po.generateFVarLegacyLinearPatches = false;
  m.refiner->RefineAdaptive(po.GetRefineAdaptiveOptions());
  m.patches.reset(Far::PatchTableFactory::Create(*m.refiner, po));

  // Vertex positions at every refinement level, then the patches' local points.
  const int n_refined = m.refiner->GetNumVerticesTotal();
  m.points.resize(static_cast<std::size_t>(n_refined + m.patches->GetNumLocalPoints()));
  for (int i = 0; i < mesh.vertex_count(); ++i)
    for (int c = 0; c < 3; ++c)
      m.points[static_cast<std::size_t>(i)].x[c] = mesh.positions[static_cast<std::size_t>(i)][c];
  Far::PrimvarRefinerReal<double> primvar(*m.refiner);
  {
    Primvar<3>* src = m.points.data();
    for (int level = 1; level <= m.refiner->GetMaxLevel(); ++level) {
      Primvar<3>* dst = src + m.refiner->GetLevel(level - 1).GetNumVertices();
      primvar.Interpolate(level, src, dst);
      src = dst;
    }
  }
  // Quirk: PatchTable::ComputeLocalPointValues always reads the float stencil table (3.5
  // asserts float precision); with double-precision patches take the double table directly.
  if (const auto* st = m.patches->GetLocalPointStencilTable<double>())
    st->UpdateValues(m.points.data(), m.points.data() + n_refined);

  if (m.has_uvs) {
    const int n_fvar = m.refiner->GetNumFVarValuesTotal(0);
    m.uvs.resize(static_cast<std::size_t>(n_fvar + m.patches->GetNumLocalPointsFaceVarying(0)));
    for (std::size_t i = 0; i < mesh.uvs.size(); ++i)
      m.uvs[i].x[0] = mesh.uvs[i].x(), m.uvs[i].x[1] = mesh.uvs[i].y();
    Primvar<2>* src = m.uvs.data();
    for (int level = 1; level <= m.refiner->GetMaxLevel(); ++level) {
      Primvar<2>* dst = src + m.refiner->GetLevel(level - 1).GetNumFVarValues(0);
      primvar.InterpolateFaceVarying(level, src, dst, 0);
      src = dst;
    }
    if (const auto* st = m.patches->GetLocalPointFaceVaryingStencilTable<double>(0))
      st->UpdateValues(m.uvs.data(), m.uvs.data() + n_fvar);
  }

  m.map = std::make_unique<Far::PatchMap>(*m.patches);
  const Far::PtexIndices ptex(*m.refiner);
  m.faces = ptex.GetNumFaces();
  m.ngon_subface.assign(static_cast<std::size_t>(m.faces), 0);
  if (!loop)
    for (int f = 0; f < mesh.face_count(); ++f) {
      const int n = mesh.face_sizes[static_cast<std::size_t>(f)];
      if (n == 4) continue;
      for (int k = 0; k < n; ++k)
        m.ngon_subface[static_cast<std::size_t>(ptex.GetFaceId(f) + k)] = 1;
    }
}

SubdivisionSurface::~SubdivisionSurface() = default;

int SubdivisionSurface::face_count() const { return impl_->faces; }
bool SubdivisionSurface::has_uvs() const { return impl_->has_uvs; }
const SubdivisionOptions& SubdivisionSurface::options() const { return impl_->options; }

namespace {
// (u, v) must lie in the face's domain (to rounding): outside it the patch polynomials
// extrapolate into points that are not on the surface (found by fuzzing `wrinkle eval`).
void check_domain(const std::string& name, int face, double u, double v, bool triangles) {
  constexpr double tol = 1e-9;
  if (u >= -tol && v >= -tol && u <= 1 + tol && v <= 1 + tol && (!triangles || u + v <= 1 + tol))
    return;
  char buf[160];
  std::snprintf(buf, sizeof buf, ": (u, v) = (%.17g, %.17g) is outside face %d's domain %s", u, v,
                face, triangles ? "(u, v >= 0, u + v <= 1)" : "[0, 1] x [0, 1]");
  throw ArgumentError(name + buf);
}

// sum[3 j + c] = Σ_k w[j][k] x_k[c] over the patch's control points x_k = points[cvs[k]], in
// order of k for every sum, so that each clone rounds alike. The sums live in a local array:
// accumulating in the returned sample made the compiler store all 18 at every control point,
// since they might alias `points` (0.63× bare Far's rate; issue 20).
WRINKLE_CLONES void weighted_sums(const double (*__restrict w)[20], const int* __restrict cvs,
                                  int n, const Primvar<3>* __restrict points,
                                  double* __restrict sum) {
  double acc[18] = {};
  for (int k = 0; k < n; ++k) {
    const double* x = points[static_cast<std::size_t>(cvs[k])].x;
    for (int j = 0; j < 6; ++j)
      for (int c = 0; c < 3; ++c) acc[3 * j + c] += w[j][k] * x[c];
  }
  for (int i = 0; i < 18; ++i) sum[i] = acc[i];
}

// OpenSubdiv's patch bases return NaN for subnormal coordinates (below about 1e-310, at
// extraordinary corners; found by the robustness test). A coordinate under 2^-1000 moves the
// point by less than 1e-301 of the patch size, far below rounding: evaluate it as 0.
double flush_tiny(double x) { return std::abs(x) < 0x1p-1000 ? 0.0 : x; }
}  // namespace

SurfaceSample SubdivisionSurface::eval(int face, double u, double v) const {
  return impl_->eval(face, u, v);
}

SurfaceSample SubdivisionSurface::Impl::eval(int face, double u, double v) const {
  const Impl& m = *this;
  check_domain(m.name, face, u, v, options.scheme == SubdivisionScheme::loop);
  u = flush_tiny(u), v = flush_tiny(v);
  const Far::PatchTable::PatchHandle& h = m.find(face, u, v);
  double w[6][20];
  m.patches->EvaluateBasis(h, u, v, w[0], w[1], w[2], w[3], w[4], w[5]);
  const Far::ConstIndexArray cvs = m.patches->GetPatchVertices(h);
  double sum[18];
  weighted_sums(w, &cvs[0], cvs.size(), m.points.data(), sum);
  SurfaceSample s;
  s.p = Vec3(sum[0], sum[1], sum[2]), s.p_u = Vec3(sum[3], sum[4], sum[5]);
  s.p_v = Vec3(sum[6], sum[7], sum[8]), s.p_uu = Vec3(sum[9], sum[10], sum[11]);
  s.p_uv = Vec3(sum[12], sum[13], sum[14]), s.p_vv = Vec3(sum[15], sum[16], sum[17]);
  if (m.ngon_subface[static_cast<std::size_t>(face)]) {  // quirk: 2× and 4× on n-gon sub-faces
    s.p_u *= 0.5, s.p_v *= 0.5;
    s.p_uu *= 0.25, s.p_uv *= 0.25, s.p_vv *= 0.25;
  }
  if (m.options.scheme == SubdivisionScheme::loop &&
      m.patches->GetPatchParam(h).IsTriangleRotated()) {
    s.p_uu = -s.p_uu, s.p_uv = -s.p_uv, s.p_vv = -s.p_vv;  // quirk: negated on rotated triangles
  }
  return s;
}

void SubdivisionSurface::eval_batch(std::span<const int> face, std::span<const double> u,
                                    std::span<const double> v, std::span<SurfaceSample> out,
                                    const BatchSettings& settings) const {
  if (face.size() != u.size() || u.size() != v.size() || u.size() != out.size())
    throw ArgumentError("SubdivisionSurface::eval_batch: face, u, v and out must have one size");
  const detail::ThreadScope scope(settings.threads);
  const auto run = [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) out[i] = impl_->eval(face[i], u[i], v[i]);
  };
  try {
    detail::parallel_pieces(u.size(), 4096, thread_count(), run);
  } catch (const Error&) {
    run(0, u.size());  // throws again at the first bad point, whichever thread met one first
    throw;
  }
}

UVSample SubdivisionSurface::uv(int face, double u, double v) const {
  return impl_->uv(face, u, v);
}

UVSample SubdivisionSurface::Impl::uv(int face, double u, double v) const {
  const Impl& m = *this;
  UVSample r;
  if (!m.has_uvs) return r;
  check_domain(m.name, face, u, v, options.scheme == SubdivisionScheme::loop);
  u = flush_tiny(u), v = flush_tiny(v);
  const Far::PatchTable::PatchHandle& h = m.find(face, u, v);
  double w[20], wu[20], wv[20];
  m.patches->EvaluateBasisFaceVarying(h, u, v, w, wu, wv, nullptr, nullptr, nullptr, 0);
  const Far::ConstIndexArray cvs = m.patches->GetPatchFVarValues(h, 0);
  for (int k = 0; k < cvs.size(); ++k) {
    const double* x = m.uvs[static_cast<std::size_t>(cvs[k])].x;
    const Vec2 T(x[0], x[1]);
    r.st += w[k] * T, r.st_u += wu[k] * T, r.st_v += wv[k] * T;
  }
  if (m.ngon_subface[static_cast<std::size_t>(face)]) r.st_u *= 0.5, r.st_v *= 0.5;
  return r;
}

// One ptex face. It shares the limit surface's data, not the SubdivisionSurface object, so a
// face works however its surface was made (on the stack too) and outlives it.
class SubdivisionSurface::Face final : public Surface {
 public:
  Face(std::shared_ptr<const Impl> impl, int face) : impl_(std::move(impl)), face_(face) {}
  SurfaceSample eval(double u, double v) const override { return impl_->eval(face_, u, v); }
  std::string type() const override { return "subdivision"; }
  bool triangular() const override { return impl_->options.scheme == SubdivisionScheme::loop; }
  std::optional<UVSample> texture_coordinates(double u, double v) const override {
    if (!impl_->has_uvs) return std::nullopt;
    return impl_->uv(face_, u, v);
  }

 private:
  std::shared_ptr<const Impl> impl_;
  int face_;
};

SurfacePtr SubdivisionSurface::face(int f) const {
  if (f < 0 || f >= impl_->faces)
    throw IndexError(impl_->name + ": face " + std::to_string(f) + " out of range");
  return std::make_shared<Face>(impl_, f);
}

SubdivisionPtr make_subdivision_surface(const ControlMesh& mesh, const SubdivisionOptions& options,
                                        std::string name) {
  return std::make_shared<const SubdivisionSurface>(mesh, options, std::move(name));
}

}  // namespace wrinkle::surface
