#include "common/select.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace tg {
namespace {

// Against std::nth_element on every rank of random ranges of every size up to 120 and a few large
// ones, with many ties (values rounded to 0.5 mm, as clearances bunch) and without.
TEST(KthSmallest, TheSameValueAsNthElementAtEveryRank) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.1, 0.01);
  std::vector<size_t> sizes;
  for (size_t n = 1; n <= 120; ++n) sizes.push_back(n);
  for (size_t n : {500, 4001}) sizes.push_back(n);
  for (bool ties : {false, true}) {
    for (size_t n : sizes) {
      std::vector<double> base(n);
      for (auto& x : base) x = ties ? std::round(noise(rng) * 2000) / 2000 : noise(rng);
      const size_t step = n > 120 ? n / 37 : 1;
      for (size_t k = 0; k < n; k += step) {
        auto expected = base, got = base;
        std::nth_element(expected.begin(), expected.begin() + static_cast<long>(k), expected.end());
        ASSERT_EQ(kth_smallest(std::span<double>(got), k), expected[k]) << "n " << n << " k " << k << " ties " << ties;
        // Reordered, not changed.
        std::sort(got.begin(), got.end());
        std::sort(expected.begin(), expected.end());
        ASSERT_EQ(got, expected);
      }
    }
  }
}

TEST(KthSmallest, AllEqualSortedAndReversedRanges) {
  std::vector<float> same(1000, 0.25f);
  EXPECT_EQ(kth_smallest(std::span<float>(same), 500), 0.25f);
  std::vector<float> up(1000), down(1000);
  for (size_t i = 0; i < up.size(); ++i) {
    up[i] = static_cast<float>(i);
    down[i] = static_cast<float>(999 - i);
  }
  EXPECT_EQ(kth_smallest(std::span<float>(up), 0), 0.0f);
  EXPECT_EQ(kth_smallest(std::span<float>(down), 999), 999.0f);
  EXPECT_EQ(kth_smallest(std::span<float>(down), 321), 321.0f);
}

}  // namespace
}  // namespace tg
