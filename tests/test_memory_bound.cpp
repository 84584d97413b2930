// The growth bound around Ipopt (util/memory_bound.h): it sets the address-space limit it says,
// an allocation past it fails, and the limit before it comes back.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "util/memory_bound.h"

namespace {

rlim_t soft_limit() {
  rlimit lim{};
  getrlimit(RLIMIT_AS, &lim);
  return lim.rlim_cur;
}

double mem_total_gib() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  while (in >> key)
    if (key == "MemTotal:") {
      in >> kib;
      break;
    }
  return kib / (1024.0 * 1024.0);
}

}  // namespace

TEST(MemoryBound, AvailableMemoryIsPositiveAndAtMostThePhysical) {
  const double gib = rbc::memory::available_gib();
  EXPECT_GT(gib, 0.0);
  EXPECT_LE(gib, mem_total_gib());
}

TEST(MemoryBound, TheLimitHoldsInsideTheGuardAndIsGivenBackAfter) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer aborts on a failed allocation instead of returning null";
#endif
  const rlim_t before = soft_limit();
  {
    const rbc::memory::GrowthBound bound(0.25);
    const double expected = rbc::memory::address_space_gib() + 0.25;
    EXPECT_NEAR(bound.limit_gib(), expected, 0.05);
    EXPECT_NEAR(static_cast<double>(soft_limit()) / (1024.0 * 1024.0 * 1024.0), bound.limit_gib(), 1e-9);
    // 1 GiB does not fit in a quarter: malloc must say so rather than succeed (volatile: the
    // compiler may not drop a malloc whose result is only compared and freed).
    void* volatile p = std::malloc(std::size_t{1} << 30);
    EXPECT_EQ(p, nullptr);
    std::free(p);
  }
  EXPECT_EQ(soft_limit(), before);
  void* volatile q = std::malloc(std::size_t{1} << 30);  // the limit is gone: address space only, never touched
  EXPECT_NE(q, nullptr);
  std::free(q);
}

TEST(MemoryBound, NoBoundLeavesTheLimitAlone) {
  const rlim_t before = soft_limit();
  const rbc::memory::GrowthBound none(0);
  EXPECT_EQ(none.limit_gib(), 0.0);
  EXPECT_EQ(soft_limit(), before);
}
