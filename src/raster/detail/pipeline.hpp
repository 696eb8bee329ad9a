// The renderer's pipeline: the types its stages share and the Renderer that runs them
// (design in include/wrinkle/raster/renderer.hpp). One file per stage:
//   render_geometry.cpp      tessellation, vertex positions, window coordinates, boxes
//   render_reflection.cpp    environments of reflective objects: cube-map capture, planar mirror
//   render_setup.cpp         triangle clipping, set-up and binning to tiles
//   render_tile.cpp          per tile: visibility of the opaque objects, their shading, background
//   render_shade.cpp         shading a batch of fragments: (face, u, v), exact normals, lighting
//   render_translucency.cpp  translucent objects, back to front, blended
//   renderer.cpp             the pass loop, RenderCache and the public API
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "../../core/detail/memory.hpp"
#include "raster_core.hpp"
#include "wrinkle/bump/tessellate.hpp"
#include "wrinkle/raster/renderer.hpp"

namespace wrinkle::detail::pipeline {

// d = 0: what objects without a bump (or with bump mapping off) are evaluated with.
const DisplacementPtr& flat_displacement();

constexpr int kTile = 64;  // tile side in pixels
constexpr int kChunkTriangles =
    8192;  // triangles set up per task (fixed: results do not depend on threads)
constexpr std::size_t kVertexBlock = 4096;

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct WorldLight {  // lights in world space: every pass sees them where they are
  Vec3 position;     // or the direction towards a directional light
  Vec3 color;
  bool directional;
  bool shadow = false;
  int shadow_map_size = 2048;
};

// A light's shadow map (render_shadow.cpp): one orthographic face for a directional light, six
// cube faces for a point light; per face world → clip and the depth (window z) per texel.
struct ShadowScratch;  // render_shadow.cpp

constexpr int kShadowBand = 64;  // rows per parallel band of a shadow map

// A triangle set up in a shadow map's texels, with its polygon offset (the slope-scaled bias).
struct DepthTri {
  raster::Setup s;
  double offset;
};
// The depth rasterizer and the lookup of render_shadow.cpp (declared here for their tests): the
// texels of rows [ry0, ry1] that d covers take min(depth, z_w + offset); the lit fraction (PCF)
// at n texel points (tx, ty) and depths tz into out[k] where wanted[k], 1 where !ok[k].
void draw_depth(const DepthTri& d, int ry0, int ry1, int size, float* depth);
void pcf_kernel(const float* depth, const std::int32_t* used_bands, int size, const double* tx,
                const double* ty, const double* tz, const unsigned char* ok,
                const unsigned char* wanted, std::size_t n, double* out);

struct ShadowMap {
  int size = 0, faces = 1;
  std::array<Mat4, 6> to_clip;
  std::array<std::vector<float>, 6> depth;
  std::array<std::vector<std::int32_t>, 6> used;  // per band of rows: anything drawn (0 or 1)
  // The rasterizer's buffers (clip-space vertices, set-up triangles, bins), kept with the map so
  // that a cached render reuses their pages instead of faulting in fresh ones every frame.
  std::shared_ptr<ShadowScratch> scratch;
  /// The lit fraction (bilinear PCF over the four nearest texels) at n object-space points of
  /// an object drawn with `model`, into out[k] where wanted[k] (the others untouched): the
  /// transforms and projections vectorized over runs of one cube face, then the lookups.
  void visibility_batch(const Mat4& model, const Vec3* points, const unsigned char* wanted,
                        std::size_t n, const Vec3& light_position, bool directional,
                        double* out) const;
};

std::vector<WorldLight> to_world(const std::vector<Light>& lights, const Mat4& view);

// One render pass: a camera plus what the pass leaves out or changes.
struct Pass {
  std::vector<WorldLight> lights;
  Mat4 view, projection;
  bool flip_winding = false;       // a mirrored view: front faces are clockwise
  std::optional<Vec4> clip_plane;  // clip coordinates
  int exclude = -1;                // object left out
  bool reflections = true;         // false inside capture/mirror passes: no recursion
  // Texture footprints reach this many pixels to the neighbor points (1; 1/K in the K × K
  // passes of a supersampled render, whose samples are 1/K pixel apart).
  double footprint = 1;
};

// An object ready to rasterize and shade.
struct Prepared {
  const RenderObject* ob = nullptr;
  // The triangles drawn. A triangle mesh at resolution 1 is drawn as it is (`direct`): its own
  // vertices and triangles, triangle i being face i with (u, v) its barycentric weights of
  // corners 1 and 2; t.face and t.parameter then name one corner per vertex, where displaced
  // vertices are evaluated. Otherwise t is the grid tessellation of every face.
  Tessellation t;
  bool direct = false;
  // Every face's domain (the shading clamps every fragment's (u, v) to its face's: two virtual
  // calls a fragment, 11 % of a 4K frame, before this table).
  std::vector<bump::FaceDomain> domains;
  std::size_t vertex_count() const { return t.parameter.size(); }
  // Per vertex: inside the view volume (no clipping needed), and then its window coordinates.
  // A triangle with a vertex outside is clipped in clip coordinates, made again from the
  // position then (mvp): keeping them all was 3 MB of fresh memory a one-off render.
  std::vector<raster::WinVertex> win;
  std::vector<unsigned char> inside;
  Mat4 mv, mvp;  // model-view, and the projection times it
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
  // The mesh triangle's vertices, and the face of a grid tessellation (−1 for a mesh drawn as it
  // is): what smooth_neighbors (render_tile.cpp) compares, kept here beside the setup it reads.
  int vertex[3], face;
};

/// A chunk's set-up triangles, in its slice of the workspace's TriArena; past the slice (clipping
/// can make more triangles than the chunk has) they move to a vector of their own.
class TriList {
 public:
  void reset(Tri* slice, std::size_t capacity) {
    slice_ = slice, capacity_ = capacity, size_ = 0;
    spill_.clear();
  }
  /// Where the next triangle is set up: its place in the slice while there is room, else a
  /// scratch one. It joins the list at commit(). (Set up on the stack and copied in, a triangle
  /// was read back in 16-byte pieces from the narrower stores that had just written it, which
  /// the core cannot forward: set-up and binning took 1.15× as long.)
  Tri& next() { return spill_.empty() && size_ < capacity_ ? slice_[size_] : pending_; }
  void commit() {
    if (spill_.empty() && size_ < capacity_) {
      ++size_;
      return;
    }
    if (spill_.empty()) spill_.assign(slice_, slice_ + size_);
    spill_.push_back(pending_);
    ++size_;
  }
  std::size_t size() const { return size_; }
  /// How much of the slice holds this list's triangles (none once they moved to the vector).
  std::size_t in_slice() const { return spill_.empty() ? size_ : 0; }
  const Tri* begin() const { return spill_.empty() ? slice_ : spill_.data(); }
  const Tri* end() const { return begin() + size_; }
  const Tri& operator[](std::size_t i) const { return begin()[i]; }

 private:
  Tri* slice_ = nullptr;
  std::size_t capacity_ = 0, size_ = 0;
  std::vector<Tri> spill_;
  Tri pending_;
};

/// One buffer for every chunk's set-up triangles: in a one-off render they are the largest fresh
/// memory, and only what is touched costs (not zeroed: a page is made when a triangle is first
/// set up in it, 1.2-1.7 µs a 4 KiB page here). So the chunks' triangles are packed: each
/// thread takes blocks of kTriBlock slots in turn (`next`), and every chunk it sets up writes
/// where its last one ended. Back faces and the off-screen leave no holes: the 89k triangles torus_bump draws of
/// its 200k touch 16 MB, where a slice of its own per chunk touched all 37.
/// The triangles and their order are the same at any thread count; only where they lie is not.
struct TriArena {
  static constexpr std::size_t kTriBlock = 4 * kChunkTriangles;
  std::unique_ptr<Tri[]> data;
  std::size_t capacity = 0;
  std::size_t next = 0;  // the first slot no thread has taken (std::atomic_ref in set-up)
  struct alignas(64) Block {
    std::size_t at = 0, end = 0;  // a thread's unused slots [at, end)
  };
  std::vector<Block> blocks;  // per thread
};
static_assert(std::is_trivially_default_constructible_v<Tri>,
              "make_unique_for_overwrite must leave them unmade");

struct Chunk {
  int object = 0, first = 0, count = 0;
  TriList tris;
  std::vector<std::array<Vec3, 3>>
      clip_bary;                          // barycentrics of the original triangle per sub-vertex
  std::vector<std::uint32_t> bin_offset;  // per tile: start in bin_items (size tiles + 1)
  std::vector<std::uint32_t> bin_items;   // indices into tris, grouped by tile, in order
};

struct Framebuffer {
  int W = 0, H = 0;
  RenderTarget target = RenderTarget::rgba8;
  bool srgb = false;  // an sRGB RGBA8 target with GL_FRAMEBUFFER_SRGB (RenderSettings)
  std::vector<std::uint8_t> rgba8;
  std::vector<float> rgbaf;
};

// An RGBA8 value of linear color c: rgb encoded on an sRGB target, alpha never.
inline Rgba8 to_rgba8(const Framebuffer& fb, const Eigen::Vector4d& c) {
  if (fb.srgb) return {srgb_encode8(c[0]), srgb_encode8(c[1]), srgb_encode8(c[2]), unorm8(c[3])};
  return {unorm8(c[0]), unorm8(c[1]), unorm8(c[2]), unorm8(c[3])};
}

inline void store(Framebuffer& fb, std::size_t p, const Eigen::Vector4d& c) {
  if (fb.target == RenderTarget::rgba8) {
    const Rgba8 v = to_rgba8(fb, c);
    std::copy(v.begin(), v.end(), &fb.rgba8[4 * p]);
  } else
    for (int k = 0; k < 4; ++k)
      fb.rgbaf[4 * p + static_cast<std::size_t>(k)] = static_cast<float>(c[k]);
}

// A fragment waiting for its shading: pixel, triangle and the pixel's samples it covers.
struct Frag {
  int x, y;
  const Tri* tri;
  unsigned mask;  // bit k: sample k (1 at one sample per pixel)
};

// One tile's pixel rectangle [x0, x1] × [y0, y1] and its per-tile scratch (thread-local buffers
// of the tile pass): per sample (samples per pixel, pixel-major) the depth and the color, as the
// target stores it (RGBA8, encoded on an sRGB target, or float); the fragments and their colors.
struct TileView {
  int x0, y0, x1, y1;
  const raster::SamplePattern& pattern;
  std::vector<double>& depth;
  std::vector<Frag>& frags;
  std::vector<Eigen::Vector4d>& colors;
  std::vector<std::uint8_t>& color8;
  std::vector<float>& colorf;
  std::vector<std::uint8_t>& uniform;  // per pixel (or empty): all samples in sample 0
  /// The pixel's index in the tile's buffers.
  std::size_t local(int x, int y) const {
    return static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(x1 - x0 + 1) +
           static_cast<std::size_t>(x - x0);
  }
  /// Sample k of the pixel.
  std::size_t sample(int x, int y, int k) const {
    return local(x, y) * static_cast<std::size_t>(pattern.count) + static_cast<std::size_t>(k);
  }
};

// The depth plane at the samples of a pixel: at one sample depth_at the center, as always; at
// several, the plane at the pixel's corner plus a step per sample, clamped to [0, 1] as GL
// clamps depth. The plane is a copy of the setup's, so that a caller's stores to its depth and id
// buffers cannot alias it (the compiler keeps it in registers).
template <int S>
struct SampleDepths {
  double z0, dzdx, dzdy, wx0, wy0;
  double dz[S];
  SampleDepths(const raster::Setup& s, const raster::SamplePattern& sp)
      : z0(s.z0), dzdx(s.dzdx), dzdy(s.dzdy), wx0(s.wx[0]), wy0(s.wy[0]) {
    constexpr double step = 1.0 / raster::kSub;
    for (int k = 0; k < S; ++k) dz[k] = s.dzdx * (sp.x[k] * step) + s.dzdy * (sp.y[k] * step);
  }
  void at(int x, int y, double* z) const {
    if constexpr (S == 1) {
      z[0] = raster::depth_at(z0, dzdx, dzdy, wx0, wy0, x + 0.5, y + 0.5);
    } else {
      // std::clamp to [0, 1] written as min(max(·, 0), 1): the same value for every input, NaN
      // included, and a form the compiler vectorizes (maxpd, minpd).
      const double c = z0 + dzdx * (x - wx0) + dzdy * (y - wy0);
      for (int k = 0; k < S; ++k) z[k] = std::min(std::max(c + dz[k], 0.0), 1.0);
    }
  }
  /// The depth test at the pixel's samples: sample j (bit j of mask) wins where its depth is
  /// below d[j], and takes that depth and the id me (q[j]).
  void test(int x, int y, unsigned mask, double* d, std::uint32_t* q, std::uint32_t me) const {
#if defined(__SSE2__)
    if constexpr (S % 2 == 0) {
      // Two samples per register, without a branch: the same sums, clamps and comparisons.
      // _mm_max_pd(0, v) and _mm_min_pd(1, v) are std::max(v, 0.0) and std::min(v, 1.0) for
      // every v (the second operand when unordered).
      const __m128d c = _mm_set1_pd(z0 + dzdx * (x - wx0) + dzdy * (y - wy0));
      const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
      const __m128i id = _mm_set1_epi32(static_cast<int>(me));
      // Two mask bits as two lanes, all ones where set.
      const __m128d lanes[4] = {
          _mm_castsi128_pd(_mm_set_epi64x(0, 0)), _mm_castsi128_pd(_mm_set_epi64x(0, -1)),
          _mm_castsi128_pd(_mm_set_epi64x(-1, 0)), _mm_castsi128_pd(_mm_set_epi64x(-1, -1))};
      for (int h = 0; h < S / 2; ++h) {
        const __m128d z =
            _mm_min_pd(one, _mm_max_pd(zero, _mm_add_pd(c, _mm_loadu_pd(dz + 2 * h))));
        const __m128d old = _mm_loadu_pd(d + 2 * h);
        const __m128d wins = _mm_and_pd(lanes[(mask >> (2 * h)) & 3u], _mm_cmplt_pd(z, old));
        _mm_storeu_pd(d + 2 * h, _mm_or_pd(_mm_and_pd(wins, z), _mm_andnot_pd(wins, old)));
        // The two 64-bit lanes' masks as two 32-bit ones, for the ids.
        const __m128i w = _mm_shuffle_epi32(_mm_castpd_si128(wins), _MM_SHUFFLE(2, 0, 2, 0));
        const __m128i ids = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q + 2 * h));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(q + 2 * h),
                         _mm_or_si128(_mm_and_si128(w, id), _mm_andnot_si128(w, ids)));
      }
      return;
    }
#endif
    double z[S];
    at(x, y, z);
    for (int j = 0; j < S; ++j) {
      const bool wins = (mask >> j & 1) && z[j] < d[j];
      d[j] = wins ? z[j] : d[j];
      q[j] = wins ? me : q[j];
    }
  }
};

// A pixel's S sample ids (the visible triangles), and which samples show a given one: bit j of
// equal(v) is ids[j] == v. Four ids to a register (SSE2); one or two without.
template <int S>
struct SampleIds {
#if defined(__SSE2__)
  static constexpr int R = S >= 4 ? S / 4 : 0;  // registers
  __m128i v[R > 0 ? R : 1];
#endif
  const std::uint32_t* ids;
  explicit SampleIds(const std::uint32_t* p) : ids(p) {
#if defined(__SSE2__)
    for (int r = 0; r < R; ++r) v[r] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 4 * r));
#endif
  }
  unsigned equal(std::uint32_t id) const {
#if defined(__SSE2__)
    if constexpr (R > 0) {
      const __m128i b = _mm_set1_epi32(static_cast<int>(id));
      unsigned m = 0;
      for (int r = 0; r < R; ++r)
        m |= static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(v[r], b))))
             << (4 * r);
      return m;
    }
#endif
    unsigned m = 0;
    for (int j = 0; j < S; ++j) m |= static_cast<unsigned>(ids[j] == id) << j;
    return m;
  }
};

// f(x, y, mask) for every pixel of the rectangle with a covered sample (scan() at one sample).
template <int S, class F>
inline void cover(const raster::Setup& s, const raster::SamplePattern& sp, int x0, int y0, int x1,
                  int y1, F&& f) {
  if constexpr (S == 1)
    raster::scan(s, x0, y0, x1, y1, [&](int x, int y) { f(x, y, 1u); });
  else
    raster::scan_samples<S>(s, sp, x0, y0, x1, y1, f);
}

// The big buffers of a render, kept by a RenderCache for the next one.
struct Workspace {
  std::vector<Prepared> objects;
  std::vector<Chunk> chunks;
  TriArena tri_arena;
  Framebuffer fb;
  std::vector<std::shared_ptr<ShadowMap>> shadows;  // per light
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
        tri_arena_(ws.tri_arena),
        fb_(ws.fb),
        shadow_store_(ws.shadows) {}

  /// Renders into the workspace's framebuffer.
  void run();

 private:
  void prepare();  // render_geometry.cpp
  // render_reflection.cpp
  void prepare_environment(std::size_t oi, const Vec3& lo, const Vec3& hi);
  void setup_chunks();                // render_setup.cpp
  void build_shadows();               // render_shadow.cpp
  void tile(int t, Framebuffer& fb);  // render_tile.cpp
  template <int S>
  void tile_samples(int t, Framebuffer& fb);
  template <int S>
  void resolve(const TileView& v, Framebuffer& fb) const;
  void background_tile(int x0, int y0, int x1, int y1, Framebuffer& fb) const;
  // render_translucency.cpp
  template <int S>
  long long draw_translucent(int t, const TileView& v, const Framebuffer& fb);
  /// The pixel's index in the framebuffer.
  std::size_t pixel(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(st_.width) +
           static_cast<std::size_t>(x);
  }
  // render_shade.cpp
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
  std::vector<std::shared_ptr<const ShadowMap>> shadows_;  // per light; null: no shadow
  std::vector<Prepared>& objects_;
  std::vector<Chunk>& chunks_;
  TriArena& tri_arena_;
  Framebuffer& fb_;
  std::vector<std::shared_ptr<ShadowMap>>& shadow_store_;
  std::vector<int> translucent_order_;  // object indices, in drawing order
  std::vector<std::vector<int>> object_chunks_;
  int tiles_x_ = 0, tiles_y_ = 0;
  Mat4 inv_view_proj_;
  Vec3 eye_world_;
  Eigen::Matrix3d world_to_eye_, eye_to_world_;
};

// One pass into a new framebuffer, as an image.
Image render_pass(const World& world, const RenderSettings& st, const Pass& pass,
                  RenderStats* stats);

// The six faces of a cube map seen from `center` (cube_direction orientation, 90° views).
std::array<Image, 6> capture_faces(const World& world, const std::vector<WorldLight>& lights,
                                   const Vec3& center, int size, const RenderSettings& settings,
                                   int exclude, double near, double far);

}  // namespace wrinkle::detail::pipeline
