#include "wrinkle/core/limits.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "wrinkle/core/error.hpp"

namespace wrinkle::core {

namespace {
std::atomic<std::size_t> g_budget{0};

std::size_t from_environment() {
  const char* e = std::getenv("WRINKLE_MEMORY_BUDGET");
  if (!e || !*e) return kDefaultMemoryBudget;
  char* end = nullptr;
  const double x = std::strtod(e, &end);
  double scale = 1;
  if (end && (*end == 'K' || *end == 'k'))
    scale = 1024.0, ++end;
  else if (end && (*end == 'M' || *end == 'm'))
    scale = 1024.0 * 1024, ++end;
  else if (end && (*end == 'G' || *end == 'g'))
    scale = 1024.0 * 1024 * 1024, ++end;
  if (end == e || *end || !(x > 0) || !std::isfinite(x * scale)) {
    std::fprintf(stderr,
                 "wrinkle: ignoring WRINKLE_MEMORY_BUDGET='%s' (expected bytes, or a number with "
                 "K, M or G)\n",
                 e);
    return kDefaultMemoryBudget;
  }
  return static_cast<std::size_t>(x * scale);
}
}  // namespace

std::size_t memory_budget() {
  const std::size_t b = g_budget.load();
  if (b) return b;
  static const std::size_t env = from_environment();
  return env;
}

void set_memory_budget(std::size_t bytes) { g_budget.store(bytes); }

void check_memory(std::size_t bytes, const std::string& what) {
  const std::size_t b = memory_budget();
  if (bytes <= b) return;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                " needs %.0f MiB, over the memory budget of %.0f MiB (WRINKLE_MEMORY_BUDGET)",
                static_cast<double>(bytes) / (1 << 20), static_cast<double>(b) / (1 << 20));
  throw Error(what + buf);
}

}  // namespace wrinkle::core
