// use_huge_page_heap (core/limits.hpp) and allocate_huge (src/core/detail/memory.hpp): fresh
// memory in 2 MiB pages. Each check runs in a fork()ed child, whose heap it may change.
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <sys/mman.h>
#include <sys/resource.h>

#include "../../src/core/detail/memory.hpp"
#include "test_common.hpp"
#include "wrinkle/wrinkle.hpp"

using namespace wrinkle;

namespace {

long minor_faults() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_minflt;
}

// Whether the kernel gives huge pages to advised memory ("[always]" or "[madvise]").
bool thp_on_advice() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s;
  std::getline(in, s);
  return s.find("[always]") != std::string::npos || s.find("[madvise]") != std::string::npos;
}

constexpr std::size_t kBytes = std::size_t{16} << 20;  // 4,096 pages of 4 KiB, 8 of 2 MiB

}  // namespace

TEST_CASE("use_huge_page_heap: 16 MB of fresh heap faults in huge pages", "[memory][issue20]") {
#if WRINKLE_TEST_ASAN
  WARN("not checked: AddressSanitizer replaces malloc");
  return;
#endif
  if (!thp_on_advice()) {
    WARN("not checked: transparent huge pages are off here");
    return;
  }
  const char got = test::in_child([] {
    if (!use_huge_page_heap()) return 'n';
    const long f0 = minor_faults();
    std::vector<double> a(kBytes / sizeof(double) / 4, 1.0), b(a), c(a), d(a);  // 4 MB each
    const long faults = minor_faults() - f0;
    // Every 4 KiB page would be 4,096 faults; in 2 MiB pages about a dozen.
    return faults < 200 && a[12345] + d[54321] == 2 ? 'y' : 'f';
  });
  CHECK(got == 'y');
}

TEST_CASE("allocate_huge: whole advised huge pages, not zeroed by us", "[memory][issue20]") {
#if WRINKLE_TEST_ASAN
  WARN("not checked: AddressSanitizer's shadow memory faults in 4 KiB pages of its own");
  return;
#endif
  if (!thp_on_advice()) {
    WARN("not checked: transparent huge pages are off here");
    return;
  }
  const char c = test::in_child([] {
    const long f0 = minor_faults();
    auto p = detail::allocate_huge<unsigned char>(kBytes - 1000);  // rounded up to 16 MiB
    const bool aligned = reinterpret_cast<std::uintptr_t>(p.get()) % detail::kHugePage == 0;
    std::memset(p.get(), 7, kBytes);  // the rounding is ours to use
    const long faults = minor_faults() - f0;
    return aligned && faults < 200 && p[kBytes - 1] == 7 ? 'y' : 'f';
  });
  CHECK(c == 'y');
}

TEST_CASE("populate: makes every page of a range, keeping what is in it", "[memory][issue20]") {
  // Contents: a range that starts and ends inside pages, over several 2 MiB pieces.
  std::vector<unsigned char> v(std::size_t{5} << 20);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<unsigned char>(i * 7 + i / 4099);
  detail::populate(v.data() + 3, v.size() - 8);
  detail::populate(v.data(), 0);
  bool kept = true;
  for (std::size_t i = 0; i < v.size(); ++i)
    kept &= v[i] == static_cast<unsigned char>(i * 7 + i / 4099);
  CHECK(kept);
#if WRINKLE_TEST_ASAN
  WARN("faults not counted: AddressSanitizer's shadow memory faults in pages of its own");
#else
  // Fresh memory: after populate, writing all of it faults (almost) no more.
  void* m = ::mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  REQUIRE(m != MAP_FAILED);
  const long f0 = minor_faults();
  detail::populate(m, kBytes);
  const long made = minor_faults() - f0;
  std::memset(m, 1, kBytes);
  const long faults = minor_faults() - f0 - made;
  ::munmap(m, kBytes);
  CHECK(faults < 50);  // 4,096 pages of 4 KiB unmade (8 of 2 MiB where THP is "always")
  // One fault a page: a page is written, not read first. (A read maps the shared zero page, and
  // the write after it faults again to copy it, flushing the other threads' TLBs by interrupt:
  // 8,192 faults here, and a one-off render 13 ms slower.)
  CHECK(made <= 4096 + 50);
#endif
}
