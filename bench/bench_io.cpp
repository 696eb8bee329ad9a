// Input and output throughput.
// - Readers: every reader of user input on large valid inputs, reported as bytes per second of
//   input (Google Benchmark's bytes_per_second). The hardening promise is "no parser spends
//   more than about a second per megabyte": every figure here must stay above 1 MB/s. Inputs are
//   generated at start-up into a temporary folder (nothing shipped).
// - PNG writing: the benchmark scene's 1080p frame and a 1024² noise image, through the
//   library's encoder (its default and the alternatives it was chosen from) and through
//   libspng's defaults (the encoder before it), with the file size as a counter.
//
//   build/release/bench/bench_io [--benchmark_filter=Png]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include <benchmark/benchmark.h>
#include <spng.h>
#include <unistd.h>

#include "../apps/commands/point_input.hpp"
#include "../src/texture/detail/png_encode.hpp"
#include "wrinkle/wrinkle.hpp"

namespace {

using namespace wrinkle;
namespace fs = std::filesystem;

const fs::path& folder() {
  static const fs::path d = [] {
    fs::path p =
        fs::temp_directory_path() / ("wrinkle-bench-parsers-" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

// A 400 × 400 quad grid (160,000 faces) with a wavy height, as OBJ, OFF and PLY.
const std::string& mesh_file(const std::string& ext) {
  static std::map<std::string, std::string> files;
  auto& f = files[ext];
  if (!f.empty()) return f;
  constexpr int n = 400;
  f = (folder() / ("grid." + ext)).string();
  std::ofstream out(f);
  out.precision(17);
  const int nv = (n + 1) * (n + 1), nf = n * n;
  const auto z = [](int i, int j) { return 0.1 * std::sin(0.3 * i) * std::cos(0.2 * j); };
  if (ext == "off") out << "OFF\n" << nv << ' ' << nf << " 0\n";
  if (ext == "ply")
    out << "ply\nformat ascii 1.0\nelement vertex " << nv
        << "\nproperty double x\nproperty double y\nproperty double z\n"
        << "element face " << nf << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      out << (ext == "obj" ? "v " : "") << i * 0.01 << ' ' << j * 0.01 << ' ' << z(i, j) << '\n';
  const int base = ext == "obj" ? 1 : 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i + base;
      out << (ext == "obj" ? "f " : "4 ") << a << ' ' << a + 1 << ' ' << a + n + 2 << ' '
          << a + n + 1 << '\n';
    }
  return f;
}

const std::string& image_file(const std::string& ext) {
  static std::map<std::string, std::string> files;
  auto& f = files[ext];
  if (!f.empty()) return f;
  f = (folder() / ("noise." + ext)).string();
  Image img(1024, 1024, 4);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(0, 1);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      for (int c = 0; c < 4; ++c) img.at(x, y, c) = U(rng);
  write_image(f, img);
  return f;
}

// A 708 × 708 quad grid of a torus as a .glb: 1,002,528 indexed triangles with normals and
// UVs (float, as glTF stores them), written byte by byte (header, JSON chunk, BIN chunk).
const std::string& gltf_file() {
  static std::string f;
  if (!f.empty()) return f;
  f = (folder() / "torus.glb").string();
  constexpr int n = 708;
  std::vector<float> p, nn, t;
  std::vector<std::uint32_t> idx;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double a = 2 * kPi * i / n, b = 2 * kPi * j / n;
      const Vec3 c(std::cos(a), std::sin(a), 0),
          q = c * (1 + 0.4 * std::cos(b)) + Vec3(0, 0, 0.4 * std::sin(b));
      const Vec3 m = c * std::cos(b) + Vec3(0, 0, std::sin(b));
      for (int k = 0; k < 3; ++k)
        p.push_back(static_cast<float>(q[k])), nn.push_back(static_cast<float>(m[k]));
      t.push_back(static_cast<float>(i) / n), t.push_back(static_cast<float>(j) / n);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = static_cast<std::uint32_t>(j * (n + 1) + i), b = a + 1, c = a + n + 2,
                          d = a + n + 1;
      for (const std::uint32_t x : {a, b, c, a, c, d}) idx.push_back(x);
    }
  std::string bin;
  const auto append = [&](const void* data, std::size_t bytes) {
    const std::size_t at = bin.size();
    bin.append(static_cast<const char*>(data), bytes);
    return at;
  };
  const std::size_t op = append(p.data(), p.size() * 4), on = append(nn.data(), nn.size() * 4),
                    ot = append(t.data(), t.size() * 4), oi = append(idx.data(), idx.size() * 4);
  const std::size_t nv = p.size() / 3;
  std::ostringstream js;
  js << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
     << R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},"indices":3}]}],)"
     << R"("buffers":[{"byteLength":)" << bin.size() << "}],"
     << R"("bufferViews":[{"buffer":0,"byteOffset":)" << op << R"(,"byteLength":)" << p.size() * 4
     << R"(},{"buffer":0,"byteOffset":)" << on << R"(,"byteLength":)" << nn.size() * 4
     << R"(},{"buffer":0,"byteOffset":)" << ot << R"(,"byteLength":)" << t.size() * 4
     << R"(},{"buffer":0,"byteOffset":)" << oi << R"(,"byteLength":)" << idx.size() * 4 << "}],"
     << R"("accessors":[{"bufferView":0,"componentType":5126,"count":)" << nv
     << R"(,"type":"VEC3","min":[-1.4,-1.4,-0.4],"max":[1.4,1.4,0.4]},)"
     << R"({"bufferView":1,"componentType":5126,"count":)" << nv << R"(,"type":"VEC3"},)"
     << R"({"bufferView":2,"componentType":5126,"count":)" << nv << R"(,"type":"VEC2"},)"
     << R"({"bufferView":3,"componentType":5125,"count":)" << idx.size()
     << R"(,"type":"SCALAR"}]})";
  std::string json = js.str();
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  std::ofstream out(f, std::ios::binary);
  const auto u32 = [&](std::uint32_t x) { out.write(reinterpret_cast<const char*>(&x), 4); };
  out.write("glTF", 4), u32(2),
      u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(json.size())), out.write("JSON", 4), out << json;
  u32(static_cast<std::uint32_t>(bin.size())), out.write("BIN\0", 4), out << bin;
  return f;
}

void run_file(benchmark::State& state, const std::string& path, void (*read)(const std::string&)) {
  for (auto _ : state) read(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(fs::file_size(path)));
}

void BM_Mesh(benchmark::State& state, const char* ext) {
  run_file(state, mesh_file(ext),
           [](const std::string& p) { benchmark::DoNotOptimize(read_control_mesh(p)); });
}
BENCHMARK_CAPTURE(BM_Mesh, obj, "obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Mesh, off, "off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Mesh, ply, "ply")->Unit(benchmark::kMillisecond);

// Issue 17's goal: import plus MikkTSpace of a 1 M-triangle glTF in ≤ 1.5 s on one core.
void BM_GltfImport(benchmark::State& state) {
  run_file(state, gltf_file(),
           [](const std::string& p) { benchmark::DoNotOptimize(read_gltf(p)); });
}
BENCHMARK(BM_GltfImport)->Unit(benchmark::kMillisecond);

void BM_GltfImportMikkTSpace(benchmark::State& state) {
  run_file(state, gltf_file(), [](const std::string& p) {
    const TriangleMesh m = merge_primitives(read_gltf(p));
    benchmark::DoNotOptimize(mikktspace_tangents(m));
  });
}
BENCHMARK(BM_GltfImportMikkTSpace)->Unit(benchmark::kMillisecond);

void BM_Image(benchmark::State& state, const char* ext) {
  run_file(state, image_file(ext),
           [](const std::string& p) { benchmark::DoNotOptimize(read_image(p)); });
}
BENCHMARK_CAPTURE(BM_Image, png, "png")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Image, exr, "exr")->Unit(benchmark::kMillisecond);

// A displacement spec of 5,000 summed terms (about 0.4 MB of JSON).
void BM_BumpSpec(benchmark::State& state) {
  std::ostringstream j;
  j << R"({"type":"sum","terms":[)";
  for (int k = 0; k < 5000; ++k)
    j << (k ? "," : "") << R"({"type":"waves","amplitude":)" << 0.001 * (k % 7) << R"(,"fu":)"
      << k % 13 << R"(,"fv":3})";
  j << "]}";
  const std::string text = j.str();
  for (auto _ : state) benchmark::DoNotOptimize(make_displacement(text));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_BumpSpec)->Unit(benchmark::kMillisecond);

// A scene of 2,000 objects (about 0.5 MB of JSON): parsing and building, no rendering.
void BM_SceneSpec(benchmark::State& state) {
  std::ostringstream j;
  j << R"({"camera":{"look_at":{"eye":[0,-8,3],"center":[0,0,0]}},"lights":[{"position":[2,2,5]}],"objects":[)";
  for (int k = 0; k < 2000; ++k)
    j << (k ? "," : "")
      << R"({"surface":{"type":"sphere","radius":0.1},"bump":{"type":"noise","amplitude":0.01,"frequency":4},)"
      << R"("model":[{"translate":[)" << k % 40 * 0.2 - 4 << ',' << k / 40 * 0.2 - 5
      << R"(,0]}],"resolution":8,)"
      << R"("material":{"shading":"phong","albedo":[0.8,0.4,0.2],"specular":0.5,"shininess":40}})";
  j << R"(],"settings":{"width":64,"height":64}})";
  const std::string text = j.str();
  for (auto _ : state) benchmark::DoNotOptimize(make_scene(text));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_SceneSpec)->Unit(benchmark::kMillisecond);

// 500,000 "face u v" lines of `wrinkle eval` input (about 20 MB).
void BM_EvalLines(benchmark::State& state) {
  std::ostringstream s;
  s.precision(17);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < 500000; ++k) s << k % 6 << ' ' << U(rng) << ' ' << U(rng) << '\n';
  const std::string text = s.str();
  for (auto _ : state) {
    std::istringstream in(text);
    benchmark::DoNotOptimize(cli::read_points(in, "bench", true));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_EvalLines)->Unit(benchmark::kMillisecond);

// --- PNG writing ------------------------------------------------------------------------

// The frame of bench_render's scene (1920 × 1080 RGBA), or a 1024² RGBA image of uniform noise
// (incompressible: deflate's worst case).
const Image& png_image(bool frame) {
  static const Image scene = [] {
    return render(make_scene(read_spec_argument(std::string("@") + WRINKLE_BENCH_SCENE)));
  }();
  static const Image noise = [] {
    Image img(1024, 1024, 4);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> U(0, 1);
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x)
        for (int c = 0; c < 4; ++c) img.at(x, y, c) = U(rng);
    return img;
  }();
  return frame ? scene : noise;
}

// The encoder before this one: the samples quantized with lround on one thread, then libspng
// with its defaults (zlib level 6, the five-filter heuristic, one deflate stream).
std::size_t libspng_png(const Image& img) {
  const int w = img.width(), h = img.height(), ch = img.channels();
  std::vector<unsigned char> raw(static_cast<std::size_t>(w) * h * ch);
  std::size_t k = 0;
  for (int y = h - 1; y >= 0; --y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < ch; ++c)
        raw[k++] = static_cast<unsigned char>(
            std::lround(std::clamp(static_cast<double>(img.at(x, y, c)), 0.0, 1.0) * 255.0));
  spng_ctx* ctx = spng_ctx_new(SPNG_CTX_ENCODER);
  spng_set_option(ctx, SPNG_ENCODE_TO_BUFFER, 1);
  spng_ihdr ihdr{};
  ihdr.width = static_cast<std::uint32_t>(w);
  ihdr.height = static_cast<std::uint32_t>(h);
  ihdr.bit_depth = 8;
  ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR_ALPHA;
  spng_set_ihdr(ctx, &ihdr);
  spng_encode_image(ctx, raw.data(), raw.size(), SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE);
  std::size_t size = 0;
  int err = 0;
  std::free(spng_get_png_buffer(ctx, &size, &err));
  spng_ctx_free(ctx);
  return size;
}

void BM_PngLibspng(benchmark::State& state) {
  const Image& img = png_image(state.range(0) != 0);
  std::size_t size = 0;
  for (auto _ : state) size = libspng_png(img);
  state.counters["bytes"] = static_cast<double>(size);
}
BENCHMARK(BM_PngLibspng)
    ->ArgName("frame")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Arguments: frame (1) or noise (0), threads, zlib level, filters (6: sub|up, 31: all five).
void BM_PngWrinkle(benchmark::State& state) {
  const Image& img = png_image(state.range(0) != 0);
  detail::PngEncoding how;
  how.threads = static_cast<int>(state.range(1));
  how.level = static_cast<int>(state.range(2));
  how.filters = static_cast<int>(state.range(3));
  std::size_t size = 0;
  for (auto _ : state) size = detail::encode_png(img, 8, "bench", how).size();
  state.counters["bytes"] = static_cast<double>(size);
}
// The default (level 4, sub|up) on 1 and 2 threads, then the alternatives on 2 threads.
BENCHMARK(BM_PngWrinkle)
    ->ArgNames({"frame", "threads", "level", "filters"})
    ->Args({1, 1, 4, 6})
    ->Args({1, 2, 4, 6})
    ->Args({0, 1, 4, 6})
    ->Args({0, 2, 4, 6})
    ->Args({1, 2, 1, 6})
    ->Args({1, 2, 3, 6})
    ->Args({1, 2, 5, 6})
    ->Args({1, 2, 6, 6})
    ->Args({1, 2, 3, 31})
    ->Args({1, 2, 4, 31})
    ->Args({1, 2, 6, 31})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(folder());
  return 0;
}
