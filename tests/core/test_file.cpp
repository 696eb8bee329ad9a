// Outputs survive failures: every writer (PNG, EXR, OBJ, PLY, JSON) is made to fail part-way
// and is killed part-way, in a child process whose file-size limit (RLIMIT_FSIZE) lies in the
// middle of the new file. A write past the limit fails with EFBIG when SIGXFSZ is ignored, and
// kills the process when it is not. Either way the previous file must be intact.
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wrinkle/wrinkle.hpp"

using namespace wrinkle;
namespace fs = std::filesystem;

namespace {

std::vector<char> bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The temporary files write_atomically left in `dir` for `name`.
std::vector<fs::path> leftovers(const fs::path& dir, const std::string& name) {
  std::vector<fs::path> r;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(name + ".tmp-", 0) == 0) r.push_back(e.path());
  return r;
}

enum class Outcome { threw, killed, other };

// Runs write() in a child whose files may not grow beyond `limit` bytes.
Outcome run_limited(std::uintmax_t limit, bool kill, const std::function<void()>& write) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (!kill) ::signal(SIGXFSZ, SIG_IGN);
    const rlimit rl{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
    if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) ::_exit(4);
    try {
      write();
    } catch (const Error&) {
      ::_exit(0);  // the documented failure
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(2);  // the write should not have succeeded
  }
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return Outcome::threw;
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGXFSZ) return Outcome::killed;
  UNSCOPED_INFO("child status " << status);
  return Outcome::other;
}

Image noise_image(int w, int h, int c, unsigned seed) {
  Image img(w, h, c);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k) img.at(x, y, k) = U(rng);
  return img;
}

TriangleMesh sphere_mesh(int resolution) {
  TessellateOptions o;
  o.resolution = resolution;
  return tessellate(make_surface_set(R"({"type":"sphere","radius":1})"), o).mesh;
}

struct Writer {
  std::string name;  // file name, whose extension picks the format
  std::function<void(const std::string&)> previous, next;
};

}  // namespace

TEST_CASE("Every writer keeps the previous file when a write fails or is killed part-way",
          "[file]") {
  const fs::path dir =
      fs::temp_directory_path() / ("wrinkle-test-file-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Image small = noise_image(8, 8, 3, 1), large = noise_image(256, 256, 3, 2);
  const TriangleMesh small_mesh = sphere_mesh(4), large_mesh = sphere_mesh(96);
  std::string big_json = "{\"values\": [";
  for (int k = 0; k < 20000; ++k) big_json += (k ? ", " : "") + std::to_string(k * 0.37);
  big_json += "]}\n";
  const std::vector<Writer> writers = {
      {"out.png", [&](const std::string& p) { write_png(p, small); },
       [&](const std::string& p) { write_png(p, large); }},
      {"out16.png", [&](const std::string& p) { write_png(p, small, 16); },
       [&](const std::string& p) { write_png(p, large, 16); }},
      {"out.exr", [&](const std::string& p) { write_exr(p, small); },
       [&](const std::string& p) { write_exr(p, large); }},
      {"out.obj", [&](const std::string& p) { write_triangle_mesh(p, small_mesh); },
       [&](const std::string& p) { write_triangle_mesh(p, large_mesh); }},
      {"out.ply", [&](const std::string& p) { write_triangle_mesh(p, small_mesh); },
       [&](const std::string& p) { write_triangle_mesh(p, large_mesh); }},
      {"out.json", [&](const std::string& p) { write_file(p, "{\"values\": []}\n"); },
       [&](const std::string& p) { write_file(p, big_json); }},
  };
  for (const Writer& w : writers) {
    INFO(w.name);
    const fs::path target = dir / w.name, reference = dir / ("reference-" + w.name);
    w.next(reference.string());  // the complete new file, for its size and content
    const std::uintmax_t full = fs::file_size(reference);
    w.previous(target.string());
    const std::vector<char> before = bytes(target);
    REQUIRE(full > 4 * before.size());
    const std::uintmax_t limit = full / 2;  // the write stops half-way
    REQUIRE(limit > before.size());

    CHECK(run_limited(limit, false, [&] { w.next(target.string()); }) == Outcome::threw);
    CHECK(bytes(target) == before);
    CHECK(leftovers(dir, w.name).empty());  // a failed write cleans up after itself

    CHECK(run_limited(limit, true, [&] { w.next(target.string()); }) == Outcome::killed);
    CHECK(bytes(target) == before);
    const std::vector<fs::path> left = leftovers(dir, w.name);  // the killed write's partial file
    REQUIRE(left.size() == 1);
    CHECK(fs::file_size(left[0]) <= limit);
    fs::remove(left[0]);

    w.next(target.string());  // unlimited: the new file replaces the old one whole
    CHECK(bytes(target) == bytes(reference));
    CHECK(leftovers(dir, w.name).empty());
  }
  fs::remove_all(dir);
}

TEST_CASE("write_file names the path it cannot write", "[file]") {
  CHECK_THROWS_WITH(write_file("/nonexistent-folder/x.json", "{}"),
                    Catch::Contains("/nonexistent-folder/x.json: cannot create"));
  CHECK_FALSE(fs::exists("/nonexistent-folder/x.json"));
}
