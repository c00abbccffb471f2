#include <gtest/gtest.h>

#include "lockstep/ack_ledger.hpp"
#include "lockstep/lookahead.hpp"
#include "lockstep/recording_progress.hpp"
#include "lockstep/sensor_counts.hpp"
#include "sim/frame_schedule.hpp"

namespace pf::lockstep {
namespace {

constexpr uint64_t kMs = 1'000'000;

TEST(Lookahead, NextFrameOfAPeriodicSensorIsStrictlyLater) {
  // 100 Hz mocap, no latency: frames at 0, 10, 20 ms.
  EXPECT_EQ(next_on_grid(0, 10 * kMs, 0), 10 * kMs);
  EXPECT_EQ(next_on_grid(2 * kMs, 10 * kMs, 0), 10 * kMs);
  EXPECT_EQ(next_on_grid(10 * kMs, 10 * kMs, 0), 20 * kMs);
  // 4 ms latency: the pose of frame 0 goes out with the truth at 4 ms.
  EXPECT_EQ(next_on_grid(0, 10 * kMs, 4 * kMs), 4 * kMs);
  EXPECT_EQ(next_on_grid(4 * kMs, 10 * kMs, 4 * kMs), 14 * kMs);
  EXPECT_EQ(next_on_grid(13 * kMs, 10 * kMs, 4 * kMs), 14 * kMs);
}

TEST(Lookahead, DegenerateGridsStayConservative) {
  EXPECT_EQ(next_on_grid(5, 0, 0), kAnyStep);
  EXPECT_EQ(next_on_grid(kNever - 3, 10, 0), kNever);
  EXPECT_EQ(earliest(7, std::nullopt), 7u);
  EXPECT_EQ(earliest(7, 3), 3u);
  EXPECT_EQ(earliest(kNever, 9), 9u);
}

TEST(AckLedger, SensingIsDueUntilEverySensorHasAnsweredAndUntilItsLookahead) {
  AckLedger ledger;
  const std::vector<std::string> sensors{"mocap", "setpoint"};
  EXPECT_FALSE(ledger.due(sensors, 0).empty());
  ledger.record("mocap", {0, 1, 10 * kMs, ""});
  EXPECT_FALSE(ledger.due(sensors, 2 * kMs).empty()) << "the set-point source has not answered";
  ledger.record("setpoint", {0, 1, 500 * kMs, ""});
  EXPECT_TRUE(ledger.due(sensors, 2 * kMs).empty());
  EXPECT_TRUE(ledger.due(sensors, 8 * kMs).empty());
  EXPECT_FALSE(ledger.due(sensors, 10 * kMs).empty()) << "a mocap frame";
  EXPECT_EQ(ledger.due(sensors, 10 * kMs), std::vector<std::string>{"mocap"}) << "only the mocap is asked";
  ledger.record("mocap", {5, 2, 20 * kMs, ""});
  EXPECT_TRUE(ledger.due(sensors, 10 * kMs + 1).empty());
  ledger.record("setpoint", {5, 1, kAnyStep, ""});
  EXPECT_FALSE(ledger.due(sensors, 12 * kMs).empty()) << "a source that cannot tell is asked every step";
}

TEST(AckLedger, AReSentOlderAnswerChangesNothing) {
  AckLedger ledger;
  ledger.record("mocap", {5, 2, 20 * kMs, ""});
  ledger.record("mocap", {4, 1, 10 * kMs, ""});
  EXPECT_EQ(ledger.published("mocap"), 2u);
  EXPECT_TRUE(ledger.answered("mocap", 5));
  EXPECT_TRUE(ledger.due({"mocap"}, 15 * kMs).empty());
  EXPECT_EQ(ledger.published("nobody"), 0u);
}

TEST(AckLedger, SilentListsWhoHasNotAnsweredTheStep) {
  AckLedger ledger;
  ledger.record("mocap", {3, 0, 0, ""});
  ledger.record("controller", {2, 0, 0, ""});
  EXPECT_EQ(ledger.silent({"mocap", "controller", "logger"}, 3), "controller, logger");
  EXPECT_EQ(ledger.silent({"mocap"}, 3), "");
}

TEST(AckLedger, AVolunteerIsAwaitedAtTheStepsItsLookaheadNamesNotAsked) {
  AckLedger ledger;
  const std::vector<std::string> sensors{"mocap", "setpoint"};
  EXPECT_EQ(ledger.to_ask(sensors, 0), sensors) << "before its first ack a volunteer is asked like any";
  ledger.record("mocap", {0, 1, 10 * kMs, "pf/mocap/pose", true});
  ledger.record("setpoint", {0, 1, 500 * kMs, "pf/setpoint", false});
  EXPECT_TRUE(ledger.volunteers("mocap"));
  EXPECT_FALSE(ledger.volunteers("setpoint"));
  EXPECT_FALSE(ledger.volunteers("nobody"));
  EXPECT_EQ(ledger.awaited_volunteers(sensors, 3, 6 * kMs), "") << "not a frame step";
  EXPECT_EQ(ledger.awaited_volunteers(sensors, 5, 10 * kMs), "mocap");
  EXPECT_TRUE(ledger.to_ask(sensors, 10 * kMs).empty()) << "a volunteer is never asked";
  EXPECT_EQ(ledger.to_ask(sensors, 500 * kMs), std::vector<std::string>{"setpoint"});
  ledger.record("mocap", {5, 2, 20 * kMs, "pf/mocap/pose", true});
  EXPECT_EQ(ledger.awaited_volunteers(sensors, 5, 10 * kMs), "") << "its ack of the step is in";
  EXPECT_EQ(ledger.awaited_volunteers(sensors, 6, 12 * kMs), "");
}

TEST(AckLedger, WithVolunteersTakesTheirCountsOrWaitsForTheirAck) {
  AckLedger ledger;
  const std::vector<std::string> sensors{"mocap", "setpoint"};
  ledger.record("mocap", {0, 1, 10 * kMs, "pf/mocap/pose", true});
  ledger.record("setpoint", {0, 1, 500 * kMs, "pf/setpoint", false});
  // What a clock built from an older copy says: the volunteer's entry is replaced, the other kept.
  const std::vector<SensorCount> clock{{"mocap", "", 0}, {"setpoint", "pf/setpoint", 1}};
  const auto quiet = ledger.with_volunteers(clock, sensors, 3, 6 * kMs);
  ASSERT_TRUE(quiet.has_value());
  EXPECT_EQ(due_on(*quiet, "pf/mocap/pose"), 1u);
  EXPECT_EQ(due_on(*quiet, "pf/setpoint"), 1u);
  EXPECT_FALSE(ledger.with_volunteers(clock, sensors, 5, 10 * kMs).has_value()) << "its frame's ack is due";
  ledger.record("mocap", {5, 2, 20 * kMs, "pf/mocap/pose", true});
  const auto framed = ledger.with_volunteers(clock, sensors, 5, 10 * kMs);
  ASSERT_TRUE(framed.has_value());
  EXPECT_EQ(due_on(*framed, "pf/mocap/pose"), 2u) << "the pose of the frame step counts";
}

TEST(AckLedger, APoseBeforeItsAckBoundsAVolunteerOnlyAtItsFirstPossibleStep) {
  // 100 Hz mocaps on a 500 Hz plant (2 ms steps), one pose per frame.
  AckLedger ledger;
  const std::vector<std::string> sensors{"mocap", "setpoint"};
  ledger.record("mocap", {0, 1, 10 * kMs, "pf/mocap/pose", true});
  ledger.record("setpoint", {0, 1, 500 * kMs, "pf/setpoint", false});
  const std::vector<SensorCount> clock = ledger.counts(sensors);
  const auto frame = ledger.with_volunteers_publishing(clock, sensors, 5, 10 * kMs, 8 * kMs, "pf/mocap/pose");
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(due_on(*frame, "pf/mocap/pose"), 2u) << "its frame's pose, if it sent one";
  EXPECT_EQ(due_on(*frame, "pf/setpoint"), 1u) << "an asked sensor's count is as acked";
  // A copy that missed an ack: the volunteer may have published at an earlier step too.
  EXPECT_FALSE(
      ledger.with_volunteers_publishing(clock, sensors, 6, 12 * kMs, 10 * kMs, "pf/mocap/pose").has_value());
  EXPECT_FALSE(
      ledger.with_volunteers_publishing(clock, sensors, 5, 10 * kMs, 8 * kMs, "pf/joystick/raw").has_value())
      << "a sensor that may publish several samples a step is not bounded by one";
  const auto quiet = ledger.with_volunteers_publishing(clock, sensors, 3, 6 * kMs, 4 * kMs, "pf/mocap/pose");
  ASSERT_TRUE(quiet.has_value()) << "no volunteer awaited: the exact counts";
  EXPECT_EQ(due_on(*quiet, "pf/mocap/pose"), 1u);
  // Two mocaps framing at one step: each may add one pose.
  ledger.record("mocap2", {0, 1, 10 * kMs, "pf/mocap/pose", true});
  const std::vector<std::string> two{"mocap", "mocap2"};
  const auto both =
      ledger.with_volunteers_publishing(ledger.counts(two), two, 5, 10 * kMs, 8 * kMs, "pf/mocap/pose");
  ASSERT_TRUE(both.has_value());
  EXPECT_EQ(due_on(*both, "pf/mocap/pose"), 4u);
  EXPECT_FALSE(
      ledger.with_volunteers_publishing({{"mocap", "", 0}}, two, 5, 10 * kMs, 8 * kMs, "pf/mocap/pose")
          .has_value())
      << "an awaited volunteer the counts leave out";
}

AckLedger::Answer promise(uint64_t step, uint64_t published, uint64_t next_ns, uint32_t frames,
                          uint64_t period_ns) {
  AckLedger::Answer a{step, published, next_ns, "pf/mocap/pose", true};
  a.promised_frames = frames;
  a.frame_period_ns = period_ns;
  return a;
}

TEST(AckLedger, APromiseCountsItsFramesAndAwaitsTheAckOnlyAtItsLast) {
  // A 100 Hz mocap on a 500 Hz plant (2 ms steps) promises 3 frames: steps 5, 10 and 15.
  AckLedger ledger;
  const std::vector<std::string> sensors{"mocap"};
  ledger.record("mocap", promise(0, 1, 10 * kMs, 3, 10 * kMs));
  for (uint64_t k = 1; k <= 15; ++k) {
    ledger.enter_step(k, k * 2 * kMs);
    ledger.enter_step(k, k * 2 * kMs);  // again: counted once
    const bool frame = k % 5 == 0;
    EXPECT_EQ(ledger.any_promised_frame(sensors), frame) << "step " << k;
    EXPECT_EQ(ledger.promised_frame_of({"setpoint", "mocap"}), frame ? "mocap" : "") << "step " << k;
    EXPECT_EQ(ledger.count("mocap").published, 1 + k / 5) << "step " << k;
    EXPECT_EQ(ledger.awaited_volunteers(sensors, k, k * 2 * kMs), k == 15 ? "mocap" : "") << "step " << k;
    EXPECT_EQ(ledger.with_volunteers(ledger.counts(sensors), sensors, k, k * 2 * kMs).has_value(), k != 15);
  }
  // At the last frame the sample bounds the count, which holds it already.
  const auto bound = ledger.with_volunteers_publishing(ledger.counts(sensors), sensors, 15, 30 * kMs,
                                                       28 * kMs, "pf/mocap/pose");
  ASSERT_TRUE(bound.has_value());
  EXPECT_EQ(due_on(*bound, "pf/mocap/pose"), 4u);
  ledger.record("mocap", promise(15, 4, 40 * kMs, 3, 10 * kMs));
  EXPECT_EQ(ledger.awaited_volunteers(sensors, 15, 30 * kMs), "");
  EXPECT_EQ(ledger.count("mocap").published, 4u);
  ledger.enter_step(16, 32 * kMs);
  EXPECT_EQ(ledger.count("mocap").published, 4u);
  EXPECT_FALSE(ledger.any_promised_frame(sensors));
}

TEST(AckLedger, APromiseFramesWhereTheMocapsFrameScheduleDoesOffTheStepGrid) {
  // 120 Hz (OptiTrack's usual rate) on a 500 Hz plant: a frame at the first step at or after each
  // multiple of the period past the step before, as sim::FrameSchedule takes them.
  const uint64_t period = 8'333'333;
  AckLedger ledger;
  ledger.record("mocap", promise(0, 1, next_on_grid(0, period, 0), 1000, period));
  sim::FrameSchedule mocap(period);
  mocap.take(0);
  uint64_t frames = 1;
  for (uint64_t k = 1; k < 2000; ++k) {
    const uint64_t stamp = k * 2 * kMs;
    ledger.enter_step(k, stamp);
    const bool frame = mocap.due(stamp);
    if (frame) {
      ++frames;
      mocap.take(stamp);
    }
    ASSERT_EQ(ledger.any_promised_frame({"mocap"}), frame) << "step " << k;
    ASSERT_EQ(ledger.count("mocap").published, frames) << "step " << k;
  }
}

TEST(AckLedger, ATrailingAckCountsTheOneStepEnteredSinceAndAGapLosesThePromise) {
  const std::vector<std::string> sensors{"mocap"};
  AckLedger trailing;
  trailing.record("mocap", promise(0, 1, 2 * kMs, 1, 2 * kMs));  // a frame every step, one promised
  trailing.enter_step(1, 2 * kMs);
  EXPECT_EQ(trailing.awaited_volunteers(sensors, 1, 2 * kMs), "mocap");
  trailing.enter_step(2, 4 * kMs);  // answered step 1 on its pose; step 2's IMU came before the ack
  EXPECT_EQ(trailing.awaited_volunteers(sensors, 2, 4 * kMs), "mocap") << "past the promise";
  trailing.record("mocap", promise(1, 2, 4 * kMs, 1, 2 * kMs));
  EXPECT_EQ(trailing.count("mocap").published, 3u) << "step 2's frame, the last promised";
  EXPECT_EQ(trailing.awaited_volunteers(sensors, 2, 4 * kMs), "mocap");
  trailing.record("mocap", promise(1, 2, 4 * kMs, 1, 2 * kMs));  // re-sent: counted once still
  EXPECT_EQ(trailing.count("mocap").published, 3u);

  AckLedger gap;
  gap.record("mocap", promise(0, 1, 2 * kMs, 5, 2 * kMs));
  gap.enter_step(1, 2 * kMs);
  gap.enter_step(3, 6 * kMs);
  EXPECT_EQ(gap.awaited_volunteers(sensors, 3, 6 * kMs), "mocap") << "step 2 was never counted";
  EXPECT_FALSE(gap.any_promised_frame(sensors));
  gap.record("mocap", promise(3, 4, 8 * kMs, 5, 2 * kMs));
  EXPECT_EQ(gap.awaited_volunteers(sensors, 3, 6 * kMs), "") << "a fresh ack starts a fresh count";
}

TEST(SensorCounts, InputsDueOnATopicAreTheSumOverItsSensors) {
  // Two mocap systems and a mission: the controller's pose gate waits for both systems' frames.
  const std::vector<SensorCount> sensors = {
      {"mocap", "pf/mocap/pose", 7}, {"setpoint", "pf/setpoint", 2}, {"mocap2", "pf/mocap/pose", 3}};
  EXPECT_EQ(due_on(sensors, "pf/mocap/pose"), 10u);
  EXPECT_EQ(due_on(sensors, "pf/setpoint"), 2u);
  EXPECT_EQ(due_on(sensors, "pf/joystick"), 0u);
  EXPECT_EQ(topics_of(sensors), (std::vector<std::string>{"pf/mocap/pose", "pf/setpoint"}));
}

TEST(SensorCounts, ASensorThatNeverAnsweredCountsNothingOnAnyTopic) {
  AckLedger ledger;
  ledger.record("mocap", {4, 5, 10 * kMs, "pf/mocap/pose"});
  ledger.record("mocap", {3, 9, 10 * kMs, "wrong"});  // older: ignored, topic included
  const auto counts = ledger.counts({"mocap", "joystick-replay"});
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_EQ(counts[0].name, "mocap");
  EXPECT_EQ(counts[0].topic, "pf/mocap/pose");
  EXPECT_EQ(counts[0].published, 5u);
  EXPECT_EQ(counts[1].name, "joystick-replay");
  EXPECT_EQ(counts[1].topic, "");
  EXPECT_EQ(counts[1].published, 0u);
  EXPECT_EQ(due_on(counts, ""), 0u);
  EXPECT_EQ(topics_of(counts), (std::vector<std::string>{"pf/mocap/pose"}));
}

StepNeeds needs(uint64_t step, std::initializer_list<StepNeeds::Need> list) {
  StepNeeds n;
  n.step = step;
  for (const auto& [slot, want] : list) n.need(slot, want);
  return n;
}

TEST(RecordingProgress, AStepIsRecordedOnceEveryTopicHoldsWhatItNeeds) {
  StepNeeds n = needs(4, {{0, 5}, {2, 3}, {2, 4}});  // slot 2: two sensors of one topic
  ASSERT_EQ(n.count, 2u);
  EXPECT_EQ(n.needs[1].want, 7u);
  std::array<uint64_t, 3> have = {5, 0, 6};
  const auto counts = [&](std::size_t slot) { return have[slot]; };
  EXPECT_FALSE(n.met(counts));
  have[2] = 7;
  EXPECT_TRUE(n.met(counts));
}

TEST(RecordingProgress, AcksComeInOrderAtMostEveryNStepsAndNeverAhead) {
  RecordingProgress progress(16);
  std::array<uint64_t, 1> have = {0};
  const auto counts = [&](std::size_t slot) { return have[slot]; };
  for (uint64_t s : {0u, 16u, 32u, 48u}) progress.queue(needs(s, {{0, s + 1}}));
  progress.queue(needs(16, {{0, 1000}}));  // a re-sent older clock: ignored
  EXPECT_EQ(progress.advance(counts), std::nullopt);
  EXPECT_TRUE(progress.pending());
  have[0] = 17;  // steps 0 and 16 are recorded: the first ack says 16
  EXPECT_EQ(progress.advance(counts), std::optional<uint64_t>(16));
  have[0] = 40;  // 32 is recorded, 16 steps past the last ack; 48 is not
  EXPECT_EQ(progress.advance(counts), std::optional<uint64_t>(32));
  EXPECT_EQ(progress.advance(counts), std::nullopt);  // nothing new
  have[0] = 49;
  EXPECT_EQ(progress.advance(counts), std::optional<uint64_t>(48));
  EXPECT_FALSE(progress.pending());
}

TEST(RecordingProgress, StepsCloserThanTheAckPeriodAreAckedTogether) {
  RecordingProgress progress(16);
  std::array<uint64_t, 1> have = {100};
  const auto counts = [&](std::size_t slot) { return have[slot]; };
  progress.queue(needs(0, {{0, 1}}));
  EXPECT_EQ(progress.advance(counts), std::optional<uint64_t>(0));
  progress.queue(needs(5, {{0, 6}}));
  EXPECT_EQ(progress.advance(counts), std::nullopt);  // recorded, but 5 < 0 + 16
  progress.queue(needs(20, {{0, 21}}));
  EXPECT_EQ(progress.advance(counts), std::optional<uint64_t>(20));
}

}  // namespace
}  // namespace pf::lockstep
