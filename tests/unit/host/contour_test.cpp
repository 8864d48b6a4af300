#include "host/envelope/contour.hpp"

#include <gtest/gtest.h>

#include "host/envelope/arm_envelope.hpp"

namespace tg::envelope {
namespace {

const Polygon kSquare = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

TEST(Contour, SignedDistanceIsNegativeInsideAndExactOutside) {
  EXPECT_NEAR(signed_distance(kSquare, {0.5, 0.5}), -0.5, 1e-12);
  EXPECT_NEAR(signed_distance(kSquare, {0.5, 0.99}), -0.01, 1e-12);
  EXPECT_NEAR(signed_distance(kSquare, {0.5, 1.01}), 0.01, 1e-12);
  EXPECT_NEAR(signed_distance(kSquare, {2, 2}), std::sqrt(2.0), 1e-12);
  // Orientation of the vertices does not matter.
  const Polygon cw = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  EXPECT_NEAR(signed_distance(cw, {0.5, 0.99}), -0.01, 1e-12);
}

TEST(Contour, NonSimplePolygonsAreNamed) {
  EXPECT_FALSE(simple_polygon_problem(kSquare));
  EXPECT_TRUE(simple_polygon_problem({{0, 0}, {1, 0}}));
  const auto bowtie = simple_polygon_problem({{0, 0}, {1, 1}, {1, 0}, {0, 1}});
  ASSERT_TRUE(bowtie);
  EXPECT_NE(bowtie->find("cross"), std::string::npos) << *bowtie;
  EXPECT_TRUE(simple_polygon_problem({{0, 0}, {1, 0}, {1, 0}, {0, 1}}));
  EXPECT_TRUE(simple_polygon_problem({{0, 0}, {1, 1}, {2, 2}}));
}

TEST(ArmEnvelope, RetractionMovesTheContourAndTheArmCarriesTheAntennas) {
  EnvelopeConfig c;
  c.actuators.push_back({"arm", {{-0.1, 0}, {0.1, 0}, {0.1, 1}, {-0.1, 1}}, {0, -1}});
  c.actuators.push_back({"antenna_1", {{-0.5, 2}, {0.5, 2}, {0.5, 2.2}, {-0.5, 2.2}}, {0, -1}});
  ArmEnvelope e(c);
  // A point 50 mm above antenna 1.
  auto cl = e.clearance({0, 2.25});
  EXPECT_EQ(cl.actuator, 1);
  EXPECT_NEAR(cl.plain_m, 0.05, 1e-12);
  e.set_retraction_mm({0, 100, 0, 0});
  EXPECT_NEAR(e.clearance({0, 2.25}).plain_m, 0.15, 1e-12);
  e.set_retraction_mm({200, 100, 0, 0});  // the arm moves the antenna too
  EXPECT_NEAR(e.clearance({0, 2.25}).plain_m, 0.35, 1e-12);
}

TEST(ArmEnvelope, DistanceAheadDependsOnTheLeadingEnd) {
  EnvelopeConfig c;
  c.actuators.push_back({"arm", {{0, 0}, {1, 0}, {1, 1}}, {0, -1}});
  c.arm_front_x_m = 0.75;
  c.arm_rear_x_m = -0.75;
  ArmEnvelope e(c);
  EXPECT_DOUBLE_EQ(e.distance_ahead_m(10.75, 1), 10.0);
  EXPECT_DOUBLE_EQ(e.distance_ahead_m(-10.75, -1), 10.0);
}

}  // namespace
}  // namespace tg::envelope
