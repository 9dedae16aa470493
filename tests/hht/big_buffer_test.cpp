// SPDX-License-Identifier: GPL-2.0-or-later
// BigVector: large storage is 2 MiB-aligned and marked for transparent huge pages (the kernel's
// own per-mapping flag, THPeligible in /proc/self/smaps, proves the advice reached it), small
// storage is plain, and either behaves as a std::vector.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>

// Private header of sift::hht: the allocator is internal.
#include "../../hht/src/big_buffer.hpp"

namespace {

namespace d = sift::hht::detail;

// The kernel's THP mode ("always", "madvise" or "never"), or "" where it is not known.
std::string thp_mode() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(f, line)) return "";
  const auto open = line.find('['), close = line.find(']');
  if (open == std::string::npos || close == std::string::npos) return "";
  return line.substr(open + 1, close - open - 1);
}

// THPeligible of the mapping that holds address p: 1, 0, or -1 if not found.
int thp_eligible(const void* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  std::ifstream f("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(f, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= a && a < hi;
      continue;
    }
    if (inside && line.rfind("THPeligible:", 0) == 0) {
      return std::stoi(line.substr(12));
    }
  }
  return -1;
}

TEST(BigVectorTest, LargeStorageIsHugePageAlignedAndKeepsItsValues) {
  const std::size_t n = (16U << 20U) / sizeof(double);  // 16 MiB
  d::BigVector<double> v(n);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % d::kHugePage, 0U);
  std::iota(v.begin(), v.end(), 0.0);
  d::BigVector<double> w = v;  // copy: another large allocation
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w.data()) % d::kHugePage, 0U);
  w.resize(n + 12345, -1.0);  // growth moves the values
  for (std::size_t i = 0; i < n; i += 4099) ASSERT_EQ(w[i], static_cast<double>(i));
  EXPECT_EQ(w.back(), -1.0);
  w.resize(10);
  w.shrink_to_fit();  // now a small, plain allocation
  EXPECT_EQ(w[9], 9.0);
}

TEST(BigVectorTest, SmallStorageIsPlain) {
  d::BigVector<double> v(1000, 2.5);
  EXPECT_EQ(v.size(), 1000U);
  EXPECT_EQ(std::accumulate(v.begin(), v.end(), 0.0), 2500.0);
}

TEST(BigVectorTest, LargeStorageIsMarkedForHugePages) {
  const std::string mode = thp_mode();
  if (mode != "always" && mode != "madvise") {
    GTEST_SKIP() << "transparent huge pages are '" << mode << "' on this kernel";
  }
  d::BigVector<double> v((8U << 20U) / sizeof(double), 1.0);
  const int eligible = thp_eligible(v.data());
  if (eligible < 0) GTEST_SKIP() << "this kernel's smaps has no THPeligible";
  EXPECT_EQ(eligible, 1);
}

TEST(BigVectorTest, AdviceOnForeignMemoryIsOnlyAHint) {
  // Too small, unaligned, or null-sized ranges are left alone without error.
  std::vector<double> v(1000);
  d::advise_huge_pages(v.data(), v.size() * sizeof(double));
  d::advise_huge_pages(v.data() + 1, 0);
  EXPECT_EQ(v[999], 0.0);
}

}  // namespace
