#include "common/config.hpp"

#include <gtest/gtest.h>

namespace tg::config {
namespace {

TEST(Config, ReadsTypedValuesAndDefaults) {
  auto n = Node::parse("rate_hz: 10\nname: F1\nenabled: true\nxyz: [1, 2.5, -3]\n");
  EXPECT_DOUBLE_EQ(n.number("rate_hz", {1, 50, "Hz"}), 10);
  EXPECT_EQ(n.text("name"), "F1");
  EXPECT_TRUE(n.boolean("enabled"));
  EXPECT_EQ(n.numbers("xyz", 3, {-10, 10}), (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(n.integer("absent", {0, 5}, 4), 4);
  EXPECT_NO_THROW(n.finish());
}

TEST(Config, UnknownKeyNamesTheKeyAndTheKnownOnes) {
  auto n = Node::parse("lidar:\n  driver: sim\n  rate_hx: 10\n");
  auto lidar = n.map("lidar");
  lidar.choice("driver", {"sim", "livox"});
  lidar.number("rate_hz", {1, 50}, 10.0);
  try {
    lidar.finish();
    FAIL() << "unknown key accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "lidar.rate_hx");
    EXPECT_EQ(e.value(), "10");
    EXPECT_NE(e.expected().find("rate_hz"), std::string::npos) << e.what();
  }
}

TEST(Config, WrongTypeAndOutOfRangeNameKeyValueAndExpectation) {
  auto n = Node::parse("rate_hz: fast\nport: 70000\nmode: turbo\n");
  try {
    n.number("rate_hz", {1, 50, "Hz"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "rate_hz");
    EXPECT_EQ(e.value(), "fast");
    EXPECT_NE(e.expected().find("1 .. 50 Hz"), std::string::npos) << e.what();
  }
  EXPECT_THROW(n.integer("port", {1, 65535}), Error);
  try {
    n.choice("mode", {"sim", "live"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("one of: sim, live"), std::string::npos) << e.what();
  }
}

TEST(Config, MissingRequiredKeyAndMissingFile) {
  auto n = Node::parse("a: 1\n");
  EXPECT_THROW(n.text("head_id"), Error);
  try {
    Node::load_file("/nonexistent/tg.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.value(), "/nonexistent/tg.yaml");
  }
}

TEST(Config, MalformedYamlGivesLineAndColumn) {
  try {
    Node::parse("a: [1, 2\nb: 3\n", "bad.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.value(), "bad.yaml");
    EXPECT_NE(e.expected().find("line"), std::string::npos) << e.what();
  }
}

TEST(Config, ListEntriesCarryTheirIndexInErrors) {
  auto n = Node::parse("heads:\n  - {id: F1}\n  - {id: F2, end: C}\n");
  auto heads = n.list("heads");
  ASSERT_EQ(heads.size(), 2u);
  try {
    heads[1].choice("end", {"A", "B"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "heads[1].end");
    EXPECT_EQ(e.value(), "C");
  }
}

TEST(Config, NonFiniteNumbersAreRejected) {
  auto n = Node::parse("x: .nan\ny: [1, .inf, 2]\n");
  EXPECT_THROW(n.number("x", {-1e9, 1e9}), Error);
  EXPECT_THROW(n.numbers("y", 3, {-1e9, 1e9}), Error);
}

}  // namespace
}  // namespace tg::config
