// Shared test fixtures: the built-in surfaces and bumps as specs, seeded random points.
#pragma once

// Whether AddressSanitizer is on: GCC says __SANITIZE_ADDRESS__, clang
// __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
#define WRINKLE_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WRINKLE_TEST_ASAN 1
#endif
#endif
#ifndef WRINKLE_TEST_ASAN
#define WRINKLE_TEST_ASAN 0
#endif

#include <random>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "wrinkle/wrinkle.hpp"

namespace wrinkle::test {

/// Runs f() (returning a char) in a fork()ed child, which a hang ends after 60 s (SIGALRM), and
/// returns what it returned: '?' if the child died, failed to report, or could not start.
template <class F>
char in_child(F f) {
  int fds[2];
  if (::pipe(fds) != 0) return '?';
  const pid_t pid = ::fork();
  if (pid < 0) return '?';
  if (pid == 0) {
    ::close(fds[0]);
    ::alarm(60);
    const char c = f();
    ::_exit(::write(fds[1], &c, 1) == 1 ? 0 : 3);
  }
  ::close(fds[1]);
  char c = '?';
  if (::read(fds[0], &c, 1) != 1) c = '?';
  ::close(fds[0]);
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return '?';
  return c;
}

struct NamedSpec {
  std::string name, json;
};

inline const std::vector<NamedSpec>& surface_specs() {
  static const std::vector<NamedSpec> s = {
      {"plane", R"({"type":"plane"})"},
      {"sphere", R"({"type":"sphere","radius":1.5})"},
      {"torus", R"({"type":"torus","major_radius":1,"minor_radius":0.4})"},
      {"cylinder", R"({"type":"cylinder","radius":0.7,"height":2})"},
      {"cone", R"({"type":"cone","radius":1,"height":1.5})"},
      {"paraboloid", R"({"type":"paraboloid","curvature":0.8})"},
      {"bezier", R"({"type":"bezier","control_points":[[0,0,0],[1,0,0.3],[2,0,-0.2],[3,0,0.1],
        [0,1,0.4],[1,1,1],[2,1,0.8],[3,1,0],[0,2,-0.3],[1,2,0.7],[2,2,1.1],[3,2,0.2],
        [0,3,0],[1,3,0.2],[2,3,-0.1],[3,3,0.3]]})"},
      {"revolution", R"({"type":"revolution","profile":[[0.5,0],[1.2,0.3],[0.8,0.8],[0.4,1.2]]})"},
  };
  return s;
}

inline const std::vector<NamedSpec>& bump_specs() {
  static const std::vector<NamedSpec> b = {
      {"waves", R"({"type":"waves","amplitude":0.05,"fu":2,"fv":3})"},
      {"gaussian", R"({"type":"gaussian","amplitude":0.05,"u0":0.45,"v0":0.55,"sigma":0.15})"},
      {"noise", R"({"type":"noise","amplitude":0.05,"frequency":3,"octaves":2,"seed":7})"},
  };
  return b;
}

/// n seeded uniform points in [lo, hi]².
inline std::vector<Vec2> random_points(int n, unsigned seed, double lo = 0.02, double hi = 0.98) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(lo, hi);
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = U(rng);
    p.emplace_back(a, U(rng));
  }
  return p;
}

}  // namespace wrinkle::test
