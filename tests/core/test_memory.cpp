// use_retaining_heap (core/limits.hpp) and populate (src/core/detail/memory.hpp): fresh memory
// made once. The heap check runs in a fork()ed child, whose heap it changes.
#include <cstring>
#include <vector>

#include <catch2/catch.hpp>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/prctl.h>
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

constexpr std::size_t kBytes = std::size_t{16} << 20;  // 4,096 pages of 4 KiB

// Faults of writing 4 MB blocks, each freed before the next is made: mapped on their own, each
// is unmapped when freed (about 1,000 faults a block); a retaining heap reuses the first one's
// pages.
long faults_of_reused_blocks() {
  const long f0 = minor_faults();
  for (int k = 0; k < 4; ++k) {
    std::vector<unsigned char> a(kBytes / 4, static_cast<unsigned char>(k));
    if (a[12345] != k) return -1;
  }
  return minor_faults() - f0;
}

}  // namespace

TEST_CASE("use_retaining_heap: a freed block's pages are reused, not made again",
          "[memory][issue20]") {
#if WRINKLE_TEST_ASAN
  WARN("not checked: AddressSanitizer replaces malloc");
  return;
#endif
  const char got = test::in_child([] {
    // glibc's default threshold, fixed (it would otherwise follow the blocks freed before):
    // every block mapped on its own, about 4,000 faults in 4 KiB pages (where THP is "always",
    // huge pages would hide them).
    if (!mallopt(M_MMAP_THRESHOLD, 128 << 10) || ::prctl(PR_SET_THP_DISABLE, 1, 0, 0, 0) != 0)
      return 'n';
    const long before = faults_of_reused_blocks();
    if (!use_retaining_heap()) return 'n';
    faults_of_reused_blocks();  // the first block's pages are made here
    const long after = faults_of_reused_blocks();
    return before > 3000 && after >= 0 && after < 100 ? 'y' : 'f';
  });
  CHECK(got == 'y');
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
  // Fresh memory: after populate (madvise here), and after touch_pages (the fallback), writing
  // all of it faults (almost) no more.
  for (const bool touch : {false, true}) {
    void* m = ::mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    REQUIRE(m != MAP_FAILED);
    const long f0 = minor_faults();
    if (touch)
      detail::touch_pages(static_cast<char*>(m) + 1, kBytes - 2);  // from and to inside a page
    else
      detail::populate(m, kBytes);
    const long made = minor_faults() - f0;
    std::memset(m, 1, kBytes);
    const long faults = minor_faults() - f0 - made;
    ::munmap(m, kBytes);
    INFO((touch ? "touch_pages" : "populate") << ": " << made << " faults, then " << faults);
    CHECK(faults < 50);  // 4,096 pages of 4 KiB unmade (8 of 2 MiB where THP is "always")
    // One fault a page: a page is written, not read first. (A read maps the shared zero page,
    // and the write after it faults again to copy it, flushing the other threads' TLBs by
    // interrupt: 8,192 faults here, and a one-off render 13 ms slower.)
    CHECK(made <= 4096 + 50);
  }
#endif
}
