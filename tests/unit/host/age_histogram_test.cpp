#include "host/app/age_histogram.hpp"

#include <gtest/gtest.h>

namespace tg::app {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(AgeHistogram, EmptyHasNoAges) {
  AgeHistogram h;
  EXPECT_EQ(h.count(), 0);
  EXPECT_EQ(h.quantile_ms(0.5), 0);
  EXPECT_EQ(h.max_ms(), 0);
  EXPECT_EQ(h.older_than_ms(0), 0);
}

TEST(AgeHistogram, QuantilesOfOneToHundredMilliseconds) {
  AgeHistogram h;
  for (int ms = 1; ms <= 100; ++ms) h.add(ms * kMs + kMs / 2);  // 1.5, 2.5, ... 100.5 ms
  EXPECT_EQ(h.count(), 100);
  EXPECT_EQ(h.quantile_ms(0.5), 50);
  EXPECT_EQ(h.quantile_ms(0.9), 90);
  EXPECT_EQ(h.quantile_ms(1.0), 100);
  EXPECT_EQ(h.quantile_ms(0.0), 1);
  EXPECT_EQ(h.max_ms(), 100);
  EXPECT_EQ(h.older_than_ms(90), 10);
  EXPECT_EQ(h.older_than_ms(100), 0);
}

TEST(AgeHistogram, NegativeAgesCountAsZeroAndHugeOnesOverflow) {
  AgeHistogram h;
  h.add(-5 * kMs);  // a clock offset between head and host: not older than now
  h.add(42'000 * kMs);
  EXPECT_EQ(h.quantile_ms(0.5), 0);
  EXPECT_EQ(h.quantile_ms(1.0), AgeHistogram::kBins);
  EXPECT_EQ(h.max_ms(), 42'000);  // the true maximum, not the overflow bin's edge
  EXPECT_EQ(h.older_than_ms(300), 1);
}

}  // namespace
}  // namespace tg::app
