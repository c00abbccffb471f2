#include <gtest/gtest.h>

#include <numbers>

#include "math/quaternion.hpp"
#include "sim/closed_loop.hpp"

using namespace pf;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

sim::ClosedLoopConfig config_for(const std::string& profile, double att_hz, double pos_hz, const std::string& noise = "none") {
  sim::ClosedLoopConfig c;
  c.profile = control::load_profile(profile);
  c.timing = sim::LoopTiming::from_rates(att_hz, pos_hz);
  c.noise = sim::noise_by_name(noise);
  return c;
}

mission::Mission hover_at_one_metre() {
  return mission::parse_mission("waypoints: [{t: 0, position: [0, 0, 1]}]\nduration_s: 5\n", "hover");
}

struct Recovery {
  double tilt_at_1s_deg = 180.0;
  double min_z = 0.0;
  sim::ClosedLoopResult result;
};

Recovery recover_from(const Quaterniond& initial, bool short_way = true) {
  auto c = config_for("paper", 4000, 4000);
  c.profile.pbc.short_way = short_way;
  c.duration_s = 4.0;
  c.initial.position = Vector3d(0, 0, 1);
  c.initial.orientation = initial;
  Recovery r;
  r.min_z = 1.0;
  r.result = sim::run_closed_loop(c, hover_at_one_metre(), [&](const sim::StepRecord& s) {
    r.min_z = std::min(r.min_z, s.truth.position.z());
    if (std::abs(s.t - 1.0) < 1e-9) r.tilt_at_1s_deg = math::tilt_angle(s.truth.orientation) * 180.0 / std::numbers::pi;
  });
  return r;
}

}  // namespace

TEST(ClosedLoop, PaperProfileIsStableAt4kHzAndReachesTheLastCorner) {
  const auto r = sim::run_closed_loop(config_for("paper", 4000, 4000), mission::load_mission("square"));
  ASSERT_FALSE(r.diverged) << r.divergence_reason;
  EXPECT_LT(r.summary.final_position_error_m, 0.05);
  EXPECT_EQ(r.steps, 100000u);
}

TEST(ClosedLoop, PaperProfileDivergesAt1kHz) {
  const auto r = sim::run_closed_loop(config_for("paper", 1000, 1000), mission::load_mission("square"));
  EXPECT_TRUE(r.diverged);
  // Until the first lateral set-point at 5 s the attitude is exactly level and nothing can grow;
  // after it the loop blows up "within a fraction of a second" (PAPER.md fact 1).
  EXPECT_GT(r.divergence_time_s, 5.0);
  EXPECT_LT(r.divergence_time_s, 6.0);
}

TEST(ClosedLoop, LabProfileIsStableAtLabRatesWithAndWithoutNoise) {
  const auto mission = mission::load_mission("square");
  const auto clean = sim::run_closed_loop(config_for("lab", 500, 100), mission);
  ASSERT_FALSE(clean.diverged) << clean.divergence_reason;
  EXPECT_LT(clean.summary.final_position_error_m, 0.05);
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    auto c = config_for("lab", 500, 100, "paper");
    c.seed = seed;
    const auto noisy = sim::run_closed_loop(c, mission);
    ASSERT_FALSE(noisy.diverged) << "seed " << seed << ": " << noisy.divergence_reason;
    EXPECT_LT(noisy.summary.final_position_error_m, 0.5) << seed;
  }
}

TEST(ClosedLoop, LabNoiseFreeIaeIsWithinFivePercentOfPaper) {
  const auto mission = mission::load_mission("square");
  const auto paper = sim::run_closed_loop(config_for("paper", 4000, 4000), mission);
  const auto lab = sim::run_closed_loop(config_for("lab", 500, 100), mission);
  ASSERT_FALSE(paper.diverged);
  ASSERT_FALSE(lab.diverged);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(lab.summary.iae_true[i], paper.summary.iae_true[i], 0.05 * paper.summary.iae_true[i]) << "axis " << i;
  }
}

TEST(ClosedLoop, NoiseIsSeededAndReproducible) {
  const auto mission = mission::load_mission("square");
  auto c = config_for("lab", 500, 100, "paper");
  c.duration_s = 3.0;
  c.seed = 5;
  const auto a = sim::run_closed_loop(c, mission);
  const auto b = sim::run_closed_loop(c, mission);
  c.seed = 6;
  const auto other = sim::run_closed_loop(c, mission);
  EXPECT_EQ(a.summary.iae_true, b.summary.iae_true);
  EXPECT_NE(a.summary.iae_true, other.summary.iae_true);
  EXPECT_GT(a.summary.iae_meas.x(), a.summary.iae_true.x());  // measurement noise shows in iae_meas
}

TEST(ClosedLoop, RecoversFrom170DegreesRoll) {
  const auto r = recover_from(Quaterniond(Eigen::AngleAxisd(170.0 * std::numbers::pi / 180.0, Vector3d::UnitX())));
  ASSERT_FALSE(r.result.diverged);
  EXPECT_LT(r.tilt_at_1s_deg, 5.0);
  EXPECT_LT(r.result.summary.final_position_error_m, 0.05);
}

TEST(ClosedLoop, RecoversFromUpsideDown) {
  const auto r = recover_from(Quaterniond(0, 1, 0, 0));
  ASSERT_FALSE(r.result.diverged);
  EXPECT_LT(r.tilt_at_1s_deg, 5.0);
  EXPECT_LT(r.result.summary.final_position_error_m, 0.05);
}

TEST(ClosedLoop, RecoversFrom180DegreesYaw) {
  // eq. 23 wants yaw 0: a half turn in yaw is the largest heading error there is.
  const auto r = recover_from(Quaterniond(0, 0, 0, 1));
  ASSERT_FALSE(r.result.diverged);
  EXPECT_LT(r.result.summary.final_position_error_m, 0.05);
  EXPECT_GT(r.min_z, 0.9);
}

TEST(ClosedLoop, ShortWayAvoidsUnwinding) {
  // A small roll stored in the other hemisphere (w < 0). Without the short way the law rotates
  // almost a full turn and loses height; with it the vehicle just levels.
  const Quaterniond small_roll(Eigen::AngleAxisd(0.2, Vector3d::UnitX()));
  const Quaterniond stored(-small_roll.w(), -small_roll.x(), -small_roll.y(), -small_roll.z());
  const auto with = recover_from(stored, true);
  const auto without = recover_from(stored, false);
  EXPECT_GT(with.min_z, 0.95);
  EXPECT_LT(without.min_z, with.min_z - 0.1);
}
