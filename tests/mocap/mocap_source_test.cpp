// The processing every motion-capture system goes through in pf-mocap, without DDS or sockets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mocap_source/axes.hpp"
#include "mocap_source/frame_processor.hpp"
#include "mocap_source/mock_source.hpp"
#include "mocap_source/velocity_estimator.hpp"

namespace pf::mocap_source {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr uint64_t kMs = 1'000'000;

// A body moved along the system's +X, +Y, +Z arrives in ENU as axes.hpp documents.
TEST(AxisPresets, ZUpIsTheIdentity) {
  EXPECT_EQ(to_world(UpAxis::Z, Vector3d(1, 0, 0)), Vector3d(1, 0, 0));
  EXPECT_EQ(to_world(UpAxis::Z, Vector3d(0, 1, 0)), Vector3d(0, 1, 0));
  EXPECT_EQ(to_world(UpAxis::Z, Vector3d(0, 0, 1)), Vector3d(0, 0, 1));
}

TEST(AxisPresets, YUpMapsUpToWorldZAndTowardsTheViewerToWorldMinusY) {
  EXPECT_EQ(to_world(UpAxis::Y, Vector3d(1, 0, 0)), Vector3d(1, 0, 0));   // +X stays east
  EXPECT_EQ(to_world(UpAxis::Y, Vector3d(0, 1, 0)), Vector3d(0, 0, 1));   // +Y (up) is world up
  EXPECT_EQ(to_world(UpAxis::Y, Vector3d(0, 0, 1)), Vector3d(0, -1, 0));  // +Z is world -y
  EXPECT_NEAR(system_to_world(UpAxis::Y).determinant(), 1.0, 1e-15);      // a rotation, not a mirror
}

TEST(AxisPresets, YUpOrientationIsTheSameRotation) {
  // A body yawed 90 degrees about the system's up axis (Y) is yawed 90 degrees about world z.
  const Quaterniond yaw_system(Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitY()));
  const Quaterniond q = to_world(UpAxis::Y, yaw_system);
  // Body x, which the system sees along its -Z after that yaw, is world +y.
  EXPECT_TRUE((q * Vector3d::UnitX()).isApprox(Vector3d(0, 1, 0), 1e-12))
      << (q * Vector3d::UnitX()).transpose();
  // The documented component form: (qw; qx, -qz, qy) composed with the frame rotation R.
  const Quaterniond level = to_world(UpAxis::Y, Quaterniond::Identity());
  EXPECT_TRUE((level * Vector3d::UnitZ()).isApprox(Vector3d(0, -1, 0), 1e-12));
}

TEST(AxisPresets, NamesParseAndUnknownIsRefused) {
  EXPECT_EQ(parse_up_axis("y-up"), UpAxis::Y);
  EXPECT_EQ(parse_up_axis("z-up"), UpAxis::Z);
  EXPECT_THROW(parse_up_axis("x-up"), std::invalid_argument);
}

TEST(VelocityEstimator, ConstantVelocityIsExactAfterTwoSamples) {
  VelocityEstimator v;
  const Vector3d vel(0.5, -0.25, 1.0);
  EXPECT_EQ(v.update(Vector3d::Zero(), 0), Vector3d::Zero());
  for (int k = 1; k < 50; ++k) {
    const Vector3d est = v.update(vel * (k * 0.01), static_cast<uint64_t>(k) * 10 * kMs);
    EXPECT_TRUE(est.isApprox(vel, 1e-9)) << k << ": " << est.transpose();
  }
}

TEST(VelocityEstimator, FollowsASineWithTheDocumentedLag) {
  // x = sin(2 pi 1 Hz t) at 100 Hz: the estimate is cos delayed by the documented lag, half a
  // frame + dt (1 - a) / a = 5 + 4 ms at a 20 Hz cutoff, with little amplitude lost.
  VelocityEstimator v(20.0);
  const double w = 2 * std::numbers::pi;
  std::vector<std::pair<double, double>> samples;  // (t, estimate)
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 0.01;
    samples.emplace_back(t,
                         v.update(Vector3d(std::sin(w * t), 0, 0), static_cast<uint64_t>(k) * 10 * kMs).x());
  }
  auto worst = [&](double lag) {
    double e = 0.0;
    for (const auto& [t, est] : samples)
      if (t >= 0.5) e = std::max(e, std::abs(est - w * std::cos(w * (t - lag))));
    return e;
  };
  double best_lag = 0.0;
  for (double lag = 0.0; lag <= 0.03; lag += 0.0005)
    if (worst(lag) < worst(best_lag)) best_lag = lag;
  EXPECT_NEAR(best_lag, 0.009, 0.002);
  EXPECT_LT(worst(best_lag), 0.01 * w);  // under 1 % of the amplitude
  EXPECT_GT(worst(0.0), 3 * worst(best_lag));
}

TEST(VelocityEstimator, AGapRestartsAtZero) {
  VelocityEstimator v(20.0, 0.25);
  v.update(Vector3d::Zero(), 0);
  v.update(Vector3d(0.01, 0, 0), 10 * kMs);
  EXPECT_EQ(v.update(Vector3d(5, 0, 0), 1000 * kMs), Vector3d::Zero());
  EXPECT_TRUE(v.update(Vector3d(5.01, 0, 0), 1010 * kMs).isApprox(Vector3d(1, 0, 0), 1e-9));
}

Frame frame(uint64_t number, uint64_t t_ns, std::vector<RigidBody> bodies) {
  Frame f;
  f.frame_number = number;
  f.capture_ns = f.received_ns = t_ns;
  f.bodies = std::move(bodies);
  return f;
}
RigidBody body(const std::string& name, Vector3d p, bool tracked = true) {
  RigidBody b;
  b.name = name;
  b.position = p;
  b.tracked = tracked;
  return b;
}

TEST(FrameProcessor, MapsBodiesToVehiclesAndIgnoresOthers) {
  FrameProcessor fp({{{"cf1", 1}, {"cf2", 7}}, UpAxis::Y});
  const auto poses = fp.process(
      frame(1, 10 * kMs, {body("cf2", {1, 2, 3}), body("wand", {0, 0, 0}), body("cf1", {0, 1, 0})}));
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].vehicle_id, 7u);
  EXPECT_EQ(poses[0].position, Vector3d(1, -3, 2));  // y-up to ENU
  EXPECT_EQ(poses[1].vehicle_id, 1u);
  EXPECT_EQ(poses[1].position, Vector3d(0, 0, 1));
  EXPECT_EQ(poses[1].stamp_ns, 10 * kMs);
  EXPECT_EQ(fp.missing_from({"cf1", "wand"}), std::vector<std::string>{"cf2"});
}

TEST(FrameProcessor, DropsDuplicatesAndOutOfOrderFramesButAcceptsARestart) {
  FrameProcessor fp({{{"cf1", 1}}});
  EXPECT_EQ(fp.process(frame(10, 100 * kMs, {body("cf1", {0, 0, 1})})).size(), 1u);
  EXPECT_TRUE(fp.process(frame(10, 101 * kMs, {body("cf1", {0, 0, 1})})).empty());
  EXPECT_TRUE(fp.process(frame(9, 102 * kMs, {body("cf1", {0, 0, 1})})).empty());
  EXPECT_EQ(fp.process(frame(11, 110 * kMs, {body("cf1", {0, 0, 1})})).size(), 1u);
  EXPECT_EQ(fp.duplicates(), 1u);
  EXPECT_EQ(fp.out_of_order(), 1u);
  // The system restarted: numbers from 1 again, 5 s later.
  EXPECT_EQ(fp.process(frame(1, 5110 * kMs, {body("cf1", {0, 0, 1})})).size(), 1u);
}

TEST(FrameProcessor, UntrackedOrNonFiniteBodiesArePassedOnUntrackedWithoutNaN) {
  FrameProcessor fp({{{"cf1", 1}}});
  fp.process(frame(1, 10 * kMs, {body("cf1", {0.5, 0, 1})}));
  auto poses = fp.process(frame(2, 20 * kMs, {body("cf1", {9, 9, 9}, false)}));
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_FALSE(poses[0].tracked);
  EXPECT_EQ(poses[0].position, Vector3d(0.5, 0, 1));  // the last good one, not the garbage
  poses = fp.process(frame(3, 30 * kMs, {body("cf1", {NAN, 0, 1})}));
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_FALSE(poses[0].tracked);
  EXPECT_TRUE(poses[0].position.allFinite());
  EXPECT_EQ(fp.stats().at("cf1").not_finite, 1u);
  EXPECT_EQ(fp.stats().at("cf1").untracked, 2u);
}

TEST(FrameProcessor, EstimatesVelocityOnlyWhenTheSystemGivesNone) {
  FrameProcessor fp({{{"cf1", 1}}});
  fp.process(frame(1, 0, {body("cf1", {0, 0, 1})}));
  auto p = fp.process(frame(2, 10 * kMs, {body("cf1", {0.01, 0, 1})}));
  EXPECT_TRUE(p[0].velocity.isApprox(Vector3d(1, 0, 0), 1e-9));
  RigidBody with = body("cf1", {0.02, 0, 1});
  with.velocity = Vector3d(0, 0, 3);
  p = fp.process(frame(3, 20 * kMs, {with}));
  EXPECT_EQ(p[0].velocity, Vector3d(0, 0, 3));
}

TEST(FrameProcessor, RefusesABadMap) {
  EXPECT_THROW(FrameProcessor({}), std::invalid_argument);
  EXPECT_THROW(FrameProcessor({{{"a", 1}, {"a", 2}}}), std::invalid_argument);
  EXPECT_THROW(FrameProcessor({{{"a", 1}, {"b", 1}}}), std::invalid_argument);
}

TEST(MockSource, DeliversItsBodiesAtItsRate) {
  MockSource mock({body("cf1", {0, 0, 1})}, 200.0);
  ASSERT_TRUE(mock.open(nullptr));
  const auto start = std::chrono::steady_clock::now();
  uint64_t frames = 0, last = 0;
  while (frames < 20) {
    if (auto f = mock.next(std::chrono::milliseconds(100))) {
      EXPECT_GT(f->frame_number, last);
      last = f->frame_number;
      ASSERT_EQ(f->bodies.size(), 1u);
      ++frames;
    }
  }
  // 20 frames at 200 Hz take about 95 ms; a loaded machine only makes it slower.
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(90));
  EXPECT_EQ(mock.announced_bodies(), std::vector<std::string>{"cf1"});
}

}  // namespace
}  // namespace pf::mocap_source
