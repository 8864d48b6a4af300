#include "host/ingest/odometry_buffer.hpp"

#include <gtest/gtest.h>

namespace tg::ingest {
namespace {

tg::odometry sample(int64_t t_ns, double chainage, double speed = 2.0, int8_t dir = 1) {
  tg::odometry m{};
  m.timestamp_ns = t_ns;
  m.chainage_m = chainage;
  m.speed_m_s = speed;
  m.direction = dir;
  m.valid = true;
  return m;
}

TEST(OdometryBuffer, InterpolatesByTimestamp) {
  OdometryBuffer b;
  ASSERT_TRUE(b.add(sample(1'000'000'000, 100.0)));
  ASSERT_TRUE(b.add(sample(1'100'000'000, 100.2)));
  const auto m = b.at(1'050'000'000);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.chainage_m, 100.1, 1e-9);
  EXPECT_EQ(m.direction, 1);
}

TEST(OdometryBuffer, ExtrapolatesOnlyABit) {
  OdometryBuffer b;
  b.add(sample(1'000'000'000, 100.0, 2.0, -1));
  const auto m = b.at(1'100'000'000);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.chainage_m, 99.8, 1e-9);  // reverse: chainage decreases
  EXPECT_FALSE(b.at(2'000'000'000).valid);
}

TEST(OdometryBuffer, RejectsInvalidAndOutOfOrderSamples) {
  OdometryBuffer b;
  EXPECT_TRUE(b.add(sample(2, 1)));
  EXPECT_FALSE(b.add(sample(1, 1)));
  auto nan = sample(3, std::nan(""));
  EXPECT_FALSE(b.add(nan));
  auto invalid = sample(4, 1);
  invalid.valid = false;
  EXPECT_FALSE(b.add(invalid));
  EXPECT_EQ(b.size(), 1u);
}

}  // namespace
}  // namespace tg::ingest
