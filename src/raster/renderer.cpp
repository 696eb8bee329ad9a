// The tiled visibility-buffer renderer (design in include/wrinkle/raster/renderer.hpp; its
// stages in detail/pipeline.hpp): a pass's loop, RenderCache and the public API.
#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "../core/detail/memory.hpp"
#include "../core/detail/parallel.hpp"
#include "detail/pipeline.hpp"
#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/threads.hpp"

namespace wrinkle::detail::pipeline {

// d = 0: what objects without a bump (or with bump mapping off) are evaluated with.
const DisplacementPtr& flat_displacement() {
  static const DisplacementPtr flat = std::make_shared<Constant>(0.0);
  return flat;
}

std::vector<WorldLight> to_world(const std::vector<Light>& lights, const Mat4& view) {
  const Mat4 inv = view.inverse();
  std::vector<WorldLight> out;
  for (const Light& l : lights)
    out.push_back({l.directional ? Vec3(inv.block<3, 3>(0, 0) * l.position)
                                 : Vec3((inv * l.position.homogeneous()).head<3>()),
                   l.color, l.directional, l.shadow, l.shadow_map_size});
  return out;
}

void Renderer::run() {
  const int W = st_.width, H = st_.height;
  if (W < 1 || H < 1 || W > 16384 || H > 16384)
    throw ArgumentError("render: width and height must be 1 … 16384, got " + std::to_string(W) +
                        " x " + std::to_string(H));
  if (st_.samples != 1 && st_.samples != 2 && st_.samples != 4 && st_.samples != 8)
    throw ArgumentError("render: samples must be 1, 2, 4 or 8, got " + std::to_string(st_.samples));
  if (!pass_.view.allFinite() || !pass_.projection.allFinite())
    throw ArgumentError("render: the camera has a non-finite matrix");
  for (const WorldLight& l : pass_.lights)
    lights_.push_back({l.directional
                           ? Vec3((pass_.view.block<3, 3>(0, 0) * l.position).normalized())
                           : Vec3((pass_.view * l.position.homogeneous()).head<3>()),
                       l.color, l.directional});
  for (const WorldLight& l : pass_.lights)
    if (l.shadow && (l.shadow_map_size < 1 || l.shadow_map_size > 16384))
      throw ArgumentError("render: a light's shadow_map_size must be 1 … 16384, got " +
                          std::to_string(l.shadow_map_size));
  prepare();
  build_shadows();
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
  fb.srgb = st_.framebuffer_srgb && st_.target == RenderTarget::rgba8;
  const std::size_t n = static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 4;
  // Every pixel is written (shaded or background): a reused buffer needs no clearing. A fresh
  // one has its pages made on all threads first (8 MB at 1080p: 2,000 faults).
  if (fb.target == RenderTarget::rgba8)
    resize_populated(fb.rgba8, n), fb.rgbaf.clear();
  else
    resize_populated(fb.rgbaf, n), fb.rgba8.clear();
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
  detail::check_threads(st.threads, "render: settings.threads");
  const int threads = thread_count(st.threads);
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

// The main pass into ws.fb; supersampled (RenderSettings::supersample) as K × K passes, each
// with its projection shifted by a sub-pixel offset in window space, into a float target,
// summed in double and stored once.
const Framebuffer& render_main(Workspace& ws, const World& world, const Mat4& view,
                               const Mat4& projection, const RenderSettings& st,
                               RenderStats* stats) {
  const int K = st.supersample;
  if (K < 1 || K > 64)
    throw ArgumentError("render: supersample must be 1 … 64, got " + std::to_string(K));
  if (K == 1) return render_into(ws, world, st, main_pass(world, view, projection), stats);
  if (st.samples != 1)
    throw ArgumentError("render: supersample " + std::to_string(K) + " needs samples 1, got " +
                        std::to_string(st.samples) + " (the supersampled image is the reference)");
  RenderSettings sub = st;
  sub.supersample = 1;
  sub.target = RenderTarget::float32;
  sub.framebuffer_srgb = false;
  const int passes = K * K;
  int done = 0;
  if (st.progress) sub.progress = [&](double f) { st.progress((done + f) / passes); };
  std::vector<double> sum;
  for (int j = 0; j < K; ++j)
    for (int i = 0; i < K; ++i, ++done) {
      // Window x moves by dx pixels when clip x moves by 2 dx w / W.
      Mat4 shift = Mat4::Identity();
      shift(0, 3) = (2 * ((i + 0.5) / K - 0.5)) / st.width;
      shift(1, 3) = (2 * ((j + 0.5) / K - 0.5)) / st.height;
      Pass pass = main_pass(world, view, shift * projection);
      pass.footprint = 1.0 / K;
      const Framebuffer& fb = render_into(ws, world, sub, pass, stats);
      if (sum.empty()) sum.assign(fb.rgbaf.size(), 0.0);
      for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += fb.rgbaf[k];
    }
  Framebuffer& fb = ws.fb;
  fb.target = st.target;
  fb.srgb = st.framebuffer_srgb && st.target == RenderTarget::rgba8;
  if (fb.target == RenderTarget::rgba8) fb.rgba8.resize(sum.size()), fb.rgbaf.clear();
  for (std::size_t p = 0; p < sum.size() / 4; ++p)
    store(fb, p,
          Eigen::Vector4d(sum[4 * p], sum[4 * p + 1], sum[4 * p + 2], sum[4 * p + 3]) / passes);
  return fb;
}

}  // namespace wrinkle::detail::pipeline

namespace wrinkle::raster {

using namespace detail::pipeline;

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
  if (!cache) {
    Workspace ws;
    return to_image(render_main(ws, world, view, projection, settings, stats));
  }
  return to_image(render_main(cache->impl().ws, world, view, projection, settings, stats));
}

Rgba8Image render_rgba8(const World& world, const Mat4& view, const Mat4& projection,
                        RenderSettings settings, RenderStats* stats, RenderCache* cache) {
  if (stats) *stats = {};
  settings.target = RenderTarget::rgba8;
  if (!cache) {
    Workspace ws;
    render_main(ws, world, view, projection, settings, stats);
    return {ws.fb.W, ws.fb.H, std::move(ws.fb.rgba8)};
  }
  const Framebuffer& fb = render_main(cache->impl().ws, world, view, projection, settings, stats);
  return {fb.W, fb.H, fb.rgba8};
}

void render_rgba8(const World& world, const Mat4& view, const Mat4& projection,
                  RenderSettings settings, Rgba8Image& out, RenderCache& cache,
                  RenderStats* stats) {
  if (stats) *stats = {};
  settings.target = RenderTarget::rgba8;
  const Framebuffer& fb = render_main(cache.impl().ws, world, view, projection, settings, stats);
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

}  // namespace wrinkle::raster
