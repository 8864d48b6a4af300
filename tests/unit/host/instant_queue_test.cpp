// One cycle per instant: the newest instant waits for every live head (or a bounded time), a backlog's
// older instants come at once, a silent head is not waited for.
#include "host/ingest/instant_queue.hpp"

#include <gtest/gtest.h>

namespace tg::ingest {
namespace {

constexpr int64_t kMs = 1'000'000;

AssembledFrame frame(const std::string& head, int64_t end_ms) {
  AssembledFrame f;
  f.head_id = head;
  f.start_ns = (end_ms - 100) * kMs;
  f.duration_ns = 100 * kMs;
  return f;
}

InstantQueueConfig config() {
  InstantQueueConfig c;
  c.same_instant_ns = 50 * kMs;
  c.wait_ns = 30 * kMs;
  c.alive_ns = 1000 * kMs;
  return c;
}

TEST(InstantQueue, TheNewestInstantWaitsForTheOtherLiveHeadThenIsOneCycle) {
  InstantQueue q({"F1", "F2"}, config());
  // Both heads heard once, so both are live.
  q.push(frame("F1", 100), 0);
  q.push(frame("F2", 101), 2 * kMs);
  auto first = q.pop_ready(2 * kMs);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].size(), 2u);
  // The next instant: F1 alone waits ...
  q.push(frame("F1", 200), 100 * kMs);
  EXPECT_TRUE(q.pop_ready(100 * kMs).empty());
  EXPECT_TRUE(q.pop_ready(110 * kMs).empty());
  // ... until F2's frame of it arrives: one instant of both heads, F1's first (end order).
  q.push(frame("F2", 202), 112 * kMs);
  const auto both = q.pop_ready(112 * kMs);
  ASSERT_EQ(both.size(), 1u);
  ASSERT_EQ(both[0].size(), 2u);
  EXPECT_EQ(both[0][0].head_id, "F1");
  EXPECT_EQ(both[0][1].head_id, "F2");
  EXPECT_EQ(q.pending(), 0u);
  EXPECT_EQ(q.instants_complete(), 2);
}

TEST(InstantQueue, AHeadThatIsLateIsWaitedForOnlyTheConfiguredTime) {
  InstantQueue q({"F1", "F2"}, config());
  q.push(frame("F1", 100), 0);
  q.push(frame("F2", 100), 0);
  q.pop_ready(0);
  q.push(frame("F1", 200), 100 * kMs);
  EXPECT_TRUE(q.pop_ready(129 * kMs).empty());
  const auto alone = q.pop_ready(130 * kMs);
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_EQ(alone[0].size(), 1u);
  EXPECT_EQ(q.instants_timed_out(), 1);
  // F2's late frame of that instant is an instant of its own (the pipeline refuses it as older).
  q.push(frame("F2", 201), 140 * kMs);
  EXPECT_EQ(q.pop_ready(140 * kMs).size(), 1u);
}

TEST(InstantQueue, ASilentHeadIsNotWaitedFor) {
  InstantQueue q({"F1", "F2", "F3"}, config());  // F3 never heard
  q.push(frame("F1", 100), 0);
  q.push(frame("F2", 100), 0);
  EXPECT_EQ(q.pop_ready(0).size(), 1u);
  // F2 silent for longer than alive_ns: F1's frames are cycles at once.
  q.push(frame("F1", 1200), 1100 * kMs);
  const auto now = q.pop_ready(1100 * kMs);
  ASSERT_EQ(now.size(), 1u);
  EXPECT_EQ(now[0].size(), 1u);
}

TEST(InstantQueue, ABacklogReleasesItsOlderInstantsAtOnceAndTheNewestWhenComplete) {
  InstantQueue q({"F1", "F2"}, config());
  // A host that fell behind finds three instants queued, the newest without F2 yet.
  for (int64_t t : {100, 200}) {
    q.push(frame("F2", t + 1), 0);
    q.push(frame("F1", t), 0);
  }
  q.push(frame("F1", 300), 0);
  const auto ready = q.pop_ready(0);
  ASSERT_EQ(ready.size(), 2u);
  for (const auto& instant : ready) EXPECT_EQ(instant.size(), 2u);
  EXPECT_EQ(ready[0][0].start_ns + ready[0][0].duration_ns, 100 * kMs);
  EXPECT_EQ(q.pending(), 1u);
  // Two frames of one head never share an instant.
  InstantQueue one({"F1"}, config());
  one.push(frame("F1", 100), 0);
  one.push(frame("F1", 120), 0);
  EXPECT_EQ(one.pop_ready(0).size(), 2u);
}

}  // namespace
}  // namespace tg::ingest
