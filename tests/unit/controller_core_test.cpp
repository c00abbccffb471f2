#include "controller/controller_core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "math/quaternion.hpp"
#include "sim/quadrotor.hpp"

using namespace pf;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {
const Quaterniond kLevel = Quaterniond::Identity();

// The core as the controller always behaved: flying from the first valid pose with a set-point.
controller::ControllerCore make_core() {
  controller::ControllerCore core(control::load_profile("lab"));
  core.set_arm_when_ready(true);
  return core;
}
control::Reference at(double x, double y, double z) {
  control::Reference r;
  r.position = Vector3d(x, y, z);
  return r;
}
constexpr uint64_t ms(double t) { return static_cast<uint64_t>(t * 1e6); }
bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
}  // namespace

TEST(ControllerCore, IdleUntilItHasASetpointAndAPose) {
  auto core = make_core();
  EXPECT_EQ(core.mode(), controller::Mode::Idle);
  EXPECT_EQ(core.on_attitude(Eigen::Quaterniond::Identity(), Vector3d::Zero(), 0)->thrust, 0.0);
  EXPECT_FALSE(core.on_pose(Vector3d::Zero(), kLevel, Vector3d::Zero(), true, 0, 0));  // no set-point yet
  ASSERT_TRUE(core.accept_setpoint(at(0, 0, 1), 0));
  EXPECT_TRUE(core.on_pose(Vector3d::Zero(), kLevel, Vector3d::Zero(), true, 0, 0));
  EXPECT_EQ(core.mode(), controller::Mode::Flying);
  EXPECT_GT(core.on_attitude(Eigen::Quaterniond::Identity(), Vector3d::Zero(), 0)->thrust, 0.0);
}

TEST(ControllerCore, NonFiniteOrAbsurdSetpointsAreDroppedAndCounted) {
  auto core = make_core();
  ASSERT_TRUE(core.accept_setpoint(at(0.5, 0, 1), 0));
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(core.accept_setpoint(at(nan, 0, 1), 0));
  EXPECT_FALSE(core.accept_setpoint(at(0, inf, 1), 0));
  EXPECT_FALSE(core.accept_setpoint(at(0, 0, 5000), 0));
  control::Reference bad_yaw = at(0, 0, 1);
  bad_yaw.yaw = nan;
  EXPECT_FALSE(core.accept_setpoint(bad_yaw, 0));
  EXPECT_EQ(core.setpoints_rejected(), 4u);
  EXPECT_EQ(core.reference().position, Vector3d(0.5, 0, 1));  // the last valid one stays
  core.on_pose(Vector3d::Zero(), kLevel, Vector3d::Zero(), true, 0, 0);
  EXPECT_EQ(core.position_output().position_error.x(), -0.5);
}

TEST(ControllerCore, InvalidPosesDoNotRunThePositionLoop) {
  auto core = make_core();
  core.accept_setpoint(at(0, 0, 1), 0);
  EXPECT_FALSE(core.on_pose(Vector3d(std::nan(""), 0, 0), kLevel, Vector3d::Zero(), true, 0, 0));
  EXPECT_FALSE(core.on_pose(Vector3d::Zero(), kLevel, Vector3d::Zero(), false, 0, 0));  // tracking lost
  EXPECT_EQ(core.poses_rejected(), 2u);
  EXPECT_EQ(core.mode(), controller::Mode::Idle);
}

// ---- Arming -------------------------------------------------------------------------------------

TEST(ControllerCore, IdleRunsTheLawAndSaysItIsNotArmed) {
  controller::ControllerCore core(control::load_profile("lab"));
  core.accept_setpoint(at(0, 0, 1), 0);
  EXPECT_TRUE(core.on_pose(Vector3d::Zero(), kLevel, Vector3d::Zero(), true, 0, 0));
  const auto out = core.on_attitude(kLevel, Vector3d::Zero(), 0);
  ASSERT_TRUE(out);
  EXPECT_GT(out->thrust, 0.0);  // the stream stays live; the disarmed vehicle ignores it
  EXPECT_EQ(core.mode(), controller::Mode::Idle);
  EXPECT_EQ(core.mode_reason(), "not armed");
  EXPECT_TRUE(core.inputs_fresh(0));
}

TEST(ControllerCore, ArmRefusesEachStaleInputByName) {
  controller::ControllerCore core(control::load_profile("lab"));
  std::string why;
  EXPECT_FALSE(core.arm(0, &why));
  EXPECT_TRUE(contains(why, "no valid pose yet")) << why;
  EXPECT_TRUE(contains(why, "no IMU sample yet")) << why;
  EXPECT_TRUE(contains(why, "no set-point yet")) << why;

  // Freshen everything at `t`, except what is named in `skip`.
  auto feed = [&](uint64_t t, const std::string& skip) {
    if (skip != "set-point") core.accept_setpoint(at(0, 0, 1), t);
    if (skip != "pose") core.on_pose(Vector3d(0, 0, 1), kLevel, Vector3d::Zero(), true, t, t);
    if (skip != "IMU") core.on_attitude(kLevel, Vector3d::Zero(), t);
  };
  feed(0, "");
  EXPECT_FALSE(core.arm(ms(530), &why));
  EXPECT_TRUE(contains(why, "pose stale (0.530 s old, limit 0.025 s)")) << why;
  EXPECT_TRUE(contains(why, "IMU stale (0.530 s old, limit 0.005 s)")) << why;
  EXPECT_FALSE(contains(why, "set-point")) << why;

  feed(ms(1000), "pose");
  why.clear();
  EXPECT_FALSE(core.arm(ms(1000), &why));
  EXPECT_EQ(why, "pose stale (1.000 s old, limit 0.025 s)");

  feed(ms(2000), "IMU");
  EXPECT_FALSE(core.arm(ms(2000), &why));
  EXPECT_EQ(why, "IMU stale (1.000 s old, limit 0.005 s)");

  feed(ms(5000), "set-point");
  EXPECT_FALSE(core.arm(ms(5000), &why));
  EXPECT_EQ(why, "set-point stale (3.000 s old, limit 2.500 s)");

  // A pose that is not tracked, or not finite, does not make the pose fresh.
  feed(ms(6000), "pose");
  core.on_pose(Vector3d(0, 0, 1), kLevel, Vector3d::Zero(), false, ms(6000), ms(6000));
  core.on_pose(Vector3d(0, 0, NAN), kLevel, Vector3d::Zero(), true, ms(6000), ms(6000));
  EXPECT_FALSE(core.arm(ms(6000), &why));
  EXPECT_TRUE(contains(why, "pose stale")) << why;
  EXPECT_EQ(core.mode(), controller::Mode::Idle);

  feed(ms(7000), "");
  EXPECT_TRUE(core.inputs_fresh(ms(7000)));
  EXPECT_TRUE(core.arm(ms(7000), &why));
  EXPECT_EQ(core.mode(), controller::Mode::Flying);
  EXPECT_EQ(core.mode_reason(), "");
  EXPECT_TRUE(core.arm(ms(7001)));  // already flying
}

TEST(ControllerCore, ArmAfterAPoseThatPrecededTheSetpointCommandsThrustAtOnce) {
  controller::ControllerCore core(control::load_profile("lab"));
  core.on_pose(Vector3d(0, 0, 1), kLevel, Vector3d::Zero(), true, 0, 0);
  core.accept_setpoint(at(0, 0, 1), ms(1));
  core.on_attitude(kLevel, Vector3d::Zero(), ms(2));
  ASSERT_TRUE(core.arm(ms(2)));
  EXPECT_NEAR(core.on_attitude(kLevel, Vector3d::Zero(), ms(3))->thrust, 0.4306 * 9.81, 1e-9);
}

TEST(ControllerCore, DisarmGoesIdleAndArmWhenReadyIsOneShot) {
  auto core = make_core();
  core.accept_setpoint(at(0, 0, 1), 0);
  core.disarm();  // a KILL before the first pose
  core.on_pose(Vector3d(0, 0, 1), kLevel, Vector3d::Zero(), true, 0, 0);
  core.on_attitude(kLevel, Vector3d::Zero(), 0);
  EXPECT_EQ(core.mode(), controller::Mode::Idle);
  ASSERT_TRUE(core.arm(0));
  core.disarm();
  EXPECT_EQ(core.mode(), controller::Mode::Idle);
  EXPECT_EQ(core.mode_reason(), "not armed");
}

TEST(ControllerCore, NonFiniteImuSamplesAreCountedAndAnswerNothing) {
  auto core = make_core();
  core.accept_setpoint(at(0, 0, 1), 0);
  core.on_pose(Vector3d(0, 0, 1), kLevel, Vector3d::Zero(), true, 0, 0);
  EXPECT_FALSE(core.on_attitude(Quaterniond(NAN, 0, 0, 0), Vector3d::Zero(), ms(1)));
  EXPECT_FALSE(core.on_attitude(kLevel, Vector3d(0, INFINITY, 0), ms(2)));
  EXPECT_EQ(core.imu_rejected(), 2u);
  EXPECT_FALSE(core.inputs_fresh(ms(2)));
}

// ---- Closed loop with the real plant -------------------------------------------------------------

namespace {

enum class PoseFeed { Normal, Stopped, Frozen, Untracked };

// 500 Hz attitude, 100 Hz pose, lab profile, rigid body integrated with RK4, ground at z = 0.
struct Flight {
  static constexpr uint64_t kStepNs = 2'000'000;
  static constexpr uint64_t kPoseEvery = 5;

  control::ControllerProfile profile = control::load_profile("lab");
  controller::ControllerCore core{profile};
  sim::QuadrotorParams params{profile.pbc.mass_kg, profile.pbc.gravity, profile.pbc.inertia_diag};
  sim::RigidBodyState truth;
  control::AttitudeLoopOutput command;
  uint64_t step = 0;
  uint64_t now_ns = 0;
  PoseFeed feed = PoseFeed::Normal;
  bool imu_on = true;
  bool resend_setpoint = true;
  sim::RigidBodyState frozen;  // what a stuck bridge keeps sending
  uint64_t last_fresh_pose_ns = 0;
  bool touched_down = false;
  double touchdown_speed_mps = std::numeric_limits<double>::quiet_NaN();
  bool feed_accel = false;  // give the core the IMU's specific force, as a real IMU would
  bool on_ground = false;

  Flight() {
    truth.position = Vector3d(0.05, -0.05, 0.95);  // off the set-point: an ideal pose at rest would repeat
    core.set_arm_when_ready(true);
    core.accept_setpoint(at(0, 0, 1), 0);
  }

  void send_pose() {
    switch (feed) {
      case PoseFeed::Normal:
        core.on_pose(truth.position, truth.orientation, truth.velocity, true, now_ns, now_ns);
        last_fresh_pose_ns = now_ns;
        frozen = truth;
        break;
      case PoseFeed::Stopped:
        break;
      case PoseFeed::Frozen:
        core.on_pose(frozen.position, frozen.orientation, frozen.velocity, true, now_ns, now_ns);
        break;
      case PoseFeed::Untracked:
        core.on_pose(truth.position, truth.orientation, truth.velocity, false, now_ns, now_ns);
        break;
    }
  }

  void run_step() {
    if (resend_setpoint && step % 500 == 0) core.accept_setpoint(core.reference(), now_ns);  // every 1 s
    if (step % kPoseEvery == 0) send_pose();
    if (imu_on) {
      std::optional<Vector3d> accel;
      // What an accelerometer reads over the step that ended: thrust / true mass, or +g at rest.
      if (feed_accel) {
        accel = on_ground ? Vector3d(truth.orientation.conjugate() * Vector3d(0, 0, params.gravity))
                          : Vector3d(0, 0, command.thrust / params.mass_kg);
      }
      if (const auto out = core.on_attitude(truth.orientation, truth.omega_body, now_ns, accel))
        command = *out;
    } else {
      core.check(now_ns);
    }
    truth = sim::rk4_step(truth, {command.thrust, command.torque_body}, params, kStepNs * 1e-9);
    on_ground = false;
    if (truth.position.z() < 0.0) {
      if (!touched_down) touchdown_speed_mps = -truth.velocity.z();
      touched_down = true;
      on_ground = true;
      truth.position.z() = 0.0;
      truth.velocity.setZero();
    }
    ++step;
    now_ns += kStepNs;
  }

  double t() const { return static_cast<double>(now_ns) * 1e-9; }
  void run_for(double seconds) {
    const uint64_t end = now_ns + static_cast<uint64_t>(seconds * 1e9);
    while (now_ns < end) run_step();
  }
};

struct Descent {
  double detection_delay_s = std::numeric_limits<double>::infinity();
  double max_tilt_deg = 0.0;
  double touchdown_speed_mps = std::numeric_limits<double>::quiet_NaN();
  double max_thrust_after_landing = 0.0;
  double max_torque_after_landing = 0.0;
  bool landed = false;
  std::string reason_at_entry;
};

// Hovers at 1 m, breaks the pose feed, and flies on until 1 s after the core declares touchdown.
Descent lose_pose(Flight& f, PoseFeed broken) {
  f.run_for(4.0);
  EXPECT_EQ(f.core.mode(), controller::Mode::Flying) << f.core.mode_reason();
  EXPECT_NEAR(f.truth.position.z(), 1.0, 0.02);
  EXPECT_EQ(f.core.poses_frozen(), 0u);
  f.feed = broken;
  Descent d;
  while (f.core.mode() != controller::Mode::Failsafe && f.t() < 5.0) f.run_step();
  d.detection_delay_s = static_cast<double>(f.now_ns - Flight::kStepNs - f.last_fresh_pose_ns) * 1e-9;
  d.reason_at_entry = f.core.mode_reason();
  const double deadline = f.t() + 10.0;
  while (!f.core.landed() && f.t() < deadline) {
    f.run_step();
    d.max_tilt_deg =
        std::max(d.max_tilt_deg, math::tilt_angle(f.truth.orientation) * 180.0 / std::numbers::pi);
    EXPECT_EQ(f.core.mode(), controller::Mode::Failsafe);
  }
  d.landed = f.core.landed();
  d.touchdown_speed_mps = f.touchdown_speed_mps;
  for (int i = 0; i < 500; ++i) {
    f.run_step();
    d.max_thrust_after_landing = std::max(d.max_thrust_after_landing, f.command.thrust);
    d.max_torque_after_landing =
        std::max(d.max_torque_after_landing, f.command.torque_body.cwiseAbs().maxCoeff());
  }
  return d;
}

void expect_soft_landing(const Descent& d, const controller::ControllerCore& core) {
  EXPECT_LE(d.detection_delay_s, 0.030);  // three pose periods
  EXPECT_TRUE(d.landed);
  EXPECT_LT(d.touchdown_speed_mps, core.failsafe_config().descent_speed_mps + 0.2);
  EXPECT_GT(d.touchdown_speed_mps, 0.0);
  EXPECT_LT(d.max_tilt_deg, 30.0);
  EXPECT_EQ(d.max_thrust_after_landing, 0.0);
  EXPECT_EQ(d.max_torque_after_landing, 0.0);
  EXPECT_EQ(core.mode_reason(), "failsafe descent: touched down, motors off");
}

// Only an ARM with fresh inputs leaves Failsafe; fresh poses alone do not.
void expect_rearm_needs_fresh_inputs(Flight& f) {
  std::string why;
  if (f.feed !=
      PoseFeed::Frozen) {  // outside Flying a repeated pose is not suspect (an ideal vehicle at rest)
    EXPECT_FALSE(f.core.arm(f.now_ns, &why));
    EXPECT_TRUE(contains(why, "pose stale")) << why;
  }
  f.feed = PoseFeed::Normal;
  f.run_for(0.1);
  EXPECT_EQ(f.core.mode(), controller::Mode::Failsafe);
  EXPECT_EQ(f.command.thrust, 0.0);
  EXPECT_TRUE(f.core.arm(f.now_ns, &why)) << why;
  EXPECT_EQ(f.core.mode(), controller::Mode::Flying);
  EXPECT_FALSE(f.core.landed());
  f.run_for(4.0);  // and it takes off again to the set-point
  EXPECT_EQ(f.core.mode(), controller::Mode::Flying) << f.core.mode_reason();
  EXPECT_NEAR(f.truth.position.z(), 1.0, 0.05);
}

}  // namespace

TEST(ControllerCoreFailsafe, PoseStopsMidHoverDescendsLevelAndLandsSoftly) {
  Flight f;
  const Descent d = lose_pose(f, PoseFeed::Stopped);
  EXPECT_TRUE(contains(d.reason_at_entry, "pose lost: last fresh pose 0.02")) << d.reason_at_entry;
  EXPECT_TRUE(contains(d.reason_at_entry, "(limit 0.025 s)")) << d.reason_at_entry;
  expect_soft_landing(d, f.core);
  expect_rearm_needs_fresh_inputs(f);
}

TEST(ControllerCoreFailsafe, FrozenPoseDescendsTheSameWay) {
  Flight f;
  const Descent d = lose_pose(f, PoseFeed::Frozen);
  EXPECT_TRUE(contains(d.reason_at_entry, "pose lost")) << d.reason_at_entry;
  EXPECT_TRUE(contains(d.reason_at_entry, "frozen since")) << d.reason_at_entry;
  EXPECT_GE(f.core.poses_frozen(), 2u);
  expect_soft_landing(d, f.core);
  expect_rearm_needs_fresh_inputs(f);
}

TEST(ControllerCoreFailsafe, UntrackedPoseDescendsTheSameWay) {
  Flight f;
  const Descent d = lose_pose(f, PoseFeed::Untracked);
  EXPECT_TRUE(contains(d.reason_at_entry, "invalid since")) << d.reason_at_entry;
  EXPECT_GE(f.core.poses_rejected(), 2u);
  expect_soft_landing(d, f.core);
  expect_rearm_needs_fresh_inputs(f);
}

TEST(ControllerCoreFailsafe, DescentHoldsTheYawAtEntry) {
  Flight f;
  control::Reference yawed = at(0, 0, 1);
  yawed.yaw = 0.8;
  f.core.accept_setpoint(yawed, 0);
  f.run_for(4.0);
  auto yaw = [&] {
    const Vector3d x = f.truth.orientation * Vector3d::UnitX();
    return std::atan2(x.y(), x.x());
  };
  f.feed = PoseFeed::Stopped;
  while (f.core.mode() != controller::Mode::Failsafe) f.run_step();
  const double yaw_at_entry = yaw();
  EXPECT_NEAR(yaw_at_entry, 0.8, 0.05);
  f.run_for(1.0);
  EXPECT_NEAR(yaw(), yaw_at_entry, 1e-3);
  EXPECT_NEAR(f.truth.velocity.z(), -0.3, 0.02);  // descending at the set speed
}

TEST(ControllerCoreFailsafe, ImuStopsIsNoticedByCheckWithoutASample) {
  Flight f;
  f.run_for(4.0);
  ASSERT_EQ(f.core.mode(), controller::Mode::Flying);
  const uint64_t last_imu = f.now_ns - Flight::kStepNs;
  // The service's timer, finer than the IMU period; poses keep coming.
  uint64_t now = last_imu;
  bool changed = false;
  while (f.core.mode() == controller::Mode::Flying && now < last_imu + ms(50)) {
    now += ms(1);
    if (now % ms(10) == 0)
      f.core.on_pose(f.truth.position, f.truth.orientation, f.truth.velocity, true, now, now);
    changed = f.core.check(now);
  }
  EXPECT_TRUE(changed);
  EXPECT_EQ(f.core.mode(), controller::Mode::Failsafe);
  EXPECT_LE(now - last_imu, ms(6));  // three IMU periods
  EXPECT_TRUE(contains(f.core.mode_reason(), "IMU lost: last sample 0.006 s old (limit 0.005 s)"))
      << f.core.mode_reason();
  EXPECT_FALSE(f.core.check(now + ms(1)));  // no change to report

  // Samples coming back do not resume anything: zero until an ARM.
  for (int i = 0; i < 10; ++i) {
    now += ms(2);
    if (now % ms(10) == 0)
      f.core.on_pose(f.truth.position, f.truth.orientation, f.truth.velocity, true, now, now);
    const auto out = f.core.on_attitude(f.truth.orientation, f.truth.omega_body, now);
    ASSERT_TRUE(out);
    EXPECT_EQ(out->thrust, 0.0);
    EXPECT_EQ(out->torque_body, Vector3d::Zero());
  }
  EXPECT_EQ(f.core.mode(), controller::Mode::Failsafe);
  f.core.on_pose(f.truth.position, f.truth.orientation, f.truth.velocity, true, now, now);
  EXPECT_TRUE(f.core.arm(now));
}

// Realtime limits are wide (a loaded host delays samples); lateness is what shows a loss within
// three frames, and only the timeout acts on it.
TEST(ControllerCoreFailsafe, PoseLateIsFlaggedWithinThreeFramesLongBeforeTheFailsafe) {
  Flight f;
  f.core = controller::ControllerCore(f.profile, {.pose_timeout_s = 0.1});
  f.core.set_arm_when_ready(true);
  f.core.accept_setpoint(at(0, 0, 1), 0);
  EXPECT_DOUBLE_EQ(f.core.failsafe_config().pose_late_s, 0.025);
  f.run_for(4.0);
  ASSERT_EQ(f.core.mode(), controller::Mode::Flying);
  EXPECT_FALSE(f.core.pose_late());

  f.feed = PoseFeed::Stopped;
  while (!f.core.pose_late() && f.t() < 5.0) f.run_step();
  const double late_after_s = static_cast<double>(f.now_ns - Flight::kStepNs - f.last_fresh_pose_ns) * 1e-9;
  EXPECT_GT(late_after_s, 0.025);
  EXPECT_LE(late_after_s, 0.027);  // the first IMU step past 2.5 frames
  EXPECT_EQ(f.core.mode(), controller::Mode::Flying) << "late is a detection, not an action";
  EXPECT_EQ(f.core.mode_reason(), "");

  // A pose again: on time, still flying.
  f.feed = PoseFeed::Normal;
  while (f.core.pose_late() && f.t() < 6.0) f.run_step();
  EXPECT_FALSE(f.core.pose_late());
  EXPECT_EQ(f.core.mode(), controller::Mode::Flying);
  EXPECT_LE(static_cast<double>(f.now_ns - f.last_fresh_pose_ns) * 1e-9, 0.004);

  // Lost for good: late first, FAILSAFE at the timeout, and then the mode says it.
  f.run_for(0.5);
  f.feed = PoseFeed::Stopped;
  while (f.core.mode() == controller::Mode::Flying && f.t() < 8.0) f.run_step();
  EXPECT_EQ(f.core.mode(), controller::Mode::Failsafe);
  EXPECT_NEAR(static_cast<double>(f.now_ns - Flight::kStepNs - f.last_fresh_pose_ns) * 1e-9, 0.1, 0.0021);
  EXPECT_FALSE(f.core.pose_late());
}

TEST(ControllerCoreFailsafe, ImuLossDuringTheDescentCutsToZero) {
  Flight f;
  f.run_for(4.0);
  f.feed = PoseFeed::Stopped;
  f.run_for(0.5);
  ASSERT_EQ(f.core.mode(), controller::Mode::Failsafe);
  ASSERT_GT(f.command.thrust, 0.0);
  f.imu_on = false;
  f.run_for(0.01);
  EXPECT_TRUE(contains(f.core.mode_reason(), "IMU lost")) << f.core.mode_reason();
  f.imu_on = true;
  f.run_step();
  EXPECT_EQ(f.command.thrust, 0.0);
}

TEST(ControllerCoreFailsafe, StaleSetpointHoldsTheLastOne) {
  Flight f;
  f.resend_setpoint = false;
  f.run_for(2.4);
  EXPECT_EQ(f.core.mode_reason(), "");
  f.run_for(0.2);
  EXPECT_EQ(f.core.mode(), controller::Mode::Flying);
  EXPECT_EQ(f.core.mode_reason(), "set-point stale, holding the last one");
  EXPECT_FALSE(f.core.inputs_fresh(f.now_ns));
  f.run_for(3.0);
  EXPECT_EQ(f.core.mode(), controller::Mode::Flying);
  EXPECT_EQ(f.core.reference().position, Vector3d(0, 0, 1));
  EXPECT_NEAR((f.truth.position - Vector3d(0, 0, 1)).norm(), 0.0, 0.01);
  EXPECT_TRUE(f.core.accept_setpoint(at(0.5, 0, 1), f.now_ns));
  EXPECT_EQ(f.core.mode_reason(), "");
  EXPECT_FALSE(f.core.check(f.now_ns));
}

// Lockstep order within a step: set-points, then poses, then the IMU sample. The very first pose
// arrives before any IMU sample, and the pose stream may start before the first set-point.
TEST(ControllerCoreFailsafe, ArmWhenReadyReproducesThePlainLawBitForBit) {
  struct Case {
    const char* profile;
    uint64_t step_ns, pose_every, steps;
  };
  for (const Case& c : {Case{"lab", 2'000'000, 5, 1500}, Case{"paper", 250'000, 1, 8000}}) {
    for (const uint64_t first_setpoint_step : {0u, 7u}) {
      SCOPED_TRACE(std::string(c.profile) + ", first set-point at step " +
                   std::to_string(first_setpoint_step));
      const auto profile = control::load_profile(c.profile);
      controller::ControllerCore core(profile);
      core.set_arm_when_ready(true);
      control::PbcController plain(profile.pbc);
      bool plain_has_reference = false, plain_has_output = false;
      control::Reference reference;
      const sim::QuadrotorParams params{profile.pbc.mass_kg, profile.pbc.gravity, profile.pbc.inertia_diag};
      sim::RigidBodyState truth;
      uint64_t first_flying_step = 0;
      for (uint64_t k = 0; k < c.steps; ++k) {
        const uint64_t now = k * c.step_ns;
        if (k == first_setpoint_step || k == c.steps * 2 / 5) {
          reference = at(k == first_setpoint_step ? 0.0 : 0.5, 0, 1);
          ASSERT_TRUE(core.accept_setpoint(reference, now));
          plain_has_reference = true;
        }
        if (k % c.pose_every == 0) {
          const bool ran = core.on_pose(truth.position, truth.orientation, truth.velocity, true, now, now);
          EXPECT_EQ(ran, plain_has_reference);
          if (plain_has_reference) {
            plain.update_position(truth.position, truth.velocity, reference, static_cast<double>(now) * 1e-9);
            plain_has_output = true;
            if (first_flying_step == 0) first_flying_step = k + 1;
            EXPECT_EQ(core.mode(), controller::Mode::Flying) << k;  // on this very pose
          } else {
            EXPECT_EQ(core.mode(), controller::Mode::Idle) << k;
          }
        }
        const auto out = core.on_attitude(truth.orientation, truth.omega_body, now);
        ASSERT_TRUE(out);
        const control::AttitudeLoopOutput expected =
            plain_has_output ? plain.update_attitude(truth.orientation, truth.omega_body)
                             : control::AttitudeLoopOutput{};
        ASSERT_EQ(out->thrust, expected.thrust) << k;
        ASSERT_EQ(out->torque_body, expected.torque_body) << k;
        ASSERT_EQ(core.last_attitude_output().attitude_error, expected.attitude_error) << k;
        ASSERT_EQ(core.position_output().force_world, plain.position_output().force_world) << k;
        ASSERT_EQ(core.position_output().omega_desired, plain.position_output().omega_desired) << k;
        truth = sim::rk4_step(truth, {out->thrust, out->torque_body}, params,
                              static_cast<double>(c.step_ns) * 1e-9);
      }
      const uint64_t first_pose_with_setpoint =
          (first_setpoint_step + c.pose_every - 1) / c.pose_every * c.pose_every;
      EXPECT_EQ(first_flying_step, first_pose_with_setpoint + 1);
      EXPECT_EQ(core.mode(), controller::Mode::Flying) << core.mode_reason();
      EXPECT_GT(truth.position.z(), 0.5);
    }
  }
}

// ---- Configuration ------------------------------------------------------------------------------

namespace {
config::Node failsafe_map(const std::string& yaml) {
  return config::Node::parse_string(yaml, "controller.yaml").child("failsafe");
}
std::string config_error(const std::string& yaml) {
  try {
    controller::read_failsafe_config(failsafe_map(yaml));
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(FailsafeConfig, DefaultsResolveFromTheProfileRates) {
  const auto lab = control::load_profile("lab");
  const auto c = controller::resolve({}, lab);
  EXPECT_DOUBLE_EQ(c.pose_timeout_s, 0.025);
  EXPECT_DOUBLE_EQ(c.pose_late_s, 0.025);
  EXPECT_DOUBLE_EQ(c.imu_timeout_s, 0.005);
  EXPECT_EQ(c.setpoint_timeout_s, 2.5);
  EXPECT_EQ(controller::ControllerCore(lab).failsafe_config().pose_timeout_s, c.pose_timeout_s);
  const auto paper = controller::resolve({}, control::load_profile("paper"));
  EXPECT_DOUBLE_EQ(paper.imu_timeout_s, 2.5 / 4000.0);
  EXPECT_THROW(controller::resolve({.pose_timeout_s = -0.1}, lab), std::invalid_argument);
}

TEST(FailsafeConfig, ReadsKeysOverTheDefaults) {
  const auto c = controller::read_failsafe_config(
      failsafe_map("failsafe: {pose_timeout_s: 0.05, setpoint_timeout_s: 0, detect_frozen_pose: false, "
                   "descent_speed_mps: 0.5, ground_z_m: -0.1}\n"));
  EXPECT_EQ(c.pose_timeout_s, 0.05);
  EXPECT_FALSE(c.detect_frozen_pose);
  EXPECT_EQ(c.descent_speed_mps, 0.5);
  EXPECT_EQ(c.ground_z_m, -0.1);
  EXPECT_EQ(c.descent_accel_mps2, 1.0);  // absent: default
  const auto r = controller::resolve(c, control::load_profile("lab"));
  EXPECT_EQ(r.pose_timeout_s, 0.05);
  EXPECT_DOUBLE_EQ(r.imu_timeout_s, 0.005);
  EXPECT_EQ(r.setpoint_timeout_s, std::numeric_limits<double>::infinity());  // 0: never stale
}

TEST(FailsafeConfig, RefusesUnknownKeysAndBadValuesNamingTheKey) {
  const std::string unknown = config_error("failsafe: {descent_sped_mps: 0.3}\n");
  EXPECT_TRUE(contains(unknown, "controller.yaml: failsafe.descent_sped_mps: unknown key")) << unknown;
  const std::string negative = config_error("failsafe: {descent_speed_mps: -0.3}\n");
  EXPECT_TRUE(contains(negative, "controller.yaml: failsafe.descent_speed_mps: value -0.3 is out of range"))
      << negative;
  EXPECT_TRUE(contains(config_error("failsafe: {descent_accel_mps2: 0}\n"), "failsafe.descent_accel_mps2"));
  EXPECT_TRUE(contains(config_error("failsafe: {pose_timeout_s: -1}\n"), "failsafe.pose_timeout_s"));
  EXPECT_TRUE(contains(config_error("failsafe: {imu_timeout_s: .nan}\n"), "failsafe.imu_timeout_s"));
  EXPECT_TRUE(
      contains(config_error("failsafe: {detect_frozen_pose: maybe}\n"), "failsafe.detect_frozen_pose"));
  EXPECT_TRUE(contains(config_error("failsafe: [1, 2]\n"), "failsafe"));
}

// The descent commands thrust from the model's mass; with the IMU's specific force fed back, a
// vehicle heavier or lighter than the model still comes down softly (with the commanded thrust
// alone, +5 % mass landed at 1.04 m/s), and a vehicle resting on the ground (accelerometer at
// +g) is recognised as landed without relying on the dead-reckoned height.
TEST(ControllerCoreFailsafe, MeasuredAccelerationKeepsTheDescentSoftDespiteAMassError) {
  // Beyond about descent_accel_mps2 / g (10 %) the model error alone uses up the allowed
  // vertical acceleration: the clamp, not the estimate, then limits the landing.
  for (const double mass_factor : {0.92, 0.95, 1.05}) {
    SCOPED_TRACE(mass_factor);
    Flight f;
    f.params.mass_kg *= mass_factor;
    f.feed_accel = true;
    f.run_for(4.0);
    ASSERT_EQ(f.core.mode(), controller::Mode::Flying);
    EXPECT_NEAR(f.truth.position.z(), 1.0, 0.15);  // no integrator: a mass error offsets the hover
    f.feed = PoseFeed::Stopped;
    const double deadline = f.t() + 15.0;
    while (!f.core.landed() && f.t() < deadline) f.run_step();
    EXPECT_TRUE(f.core.landed()) << f.core.mode_reason();
    EXPECT_TRUE(f.touched_down);
    EXPECT_LT(f.touchdown_speed_mps, f.core.failsafe_config().descent_speed_mps + 0.2);
    f.run_for(0.1);
    EXPECT_EQ(f.command.thrust, 0.0);
    EXPECT_EQ(f.truth.position.z(), 0.0);
  }
}

TEST(ControllerCore, ArmedOnTheGroundAnIdenticalPoseIsNotFrozenUntilTheThrustCouldLiftIt) {
  auto core = make_core();
  ASSERT_TRUE(core.accept_setpoint(at(0, 0, 0), 0));  // armed, waiting for a take-off
  uint64_t t = 0;
  for (int i = 0; i < 100; ++i, t += ms(10)) {  // 1 s of an ideal mocap of a vehicle at rest
    core.on_pose(Vector3d::Zero(), kLevel, Vector3d::Zero(), true, t, t);
    for (int k = 0; k < 5; ++k) core.on_attitude(kLevel, Vector3d::Zero(), t + ms(2 * k));
  }
  EXPECT_EQ(core.mode(), controller::Mode::Flying) << core.mode_reason();
  EXPECT_EQ(core.poses_frozen(), 0u);
  // Take-off asked for: the thrust exceeds the weight, and a pose that still does not move is frozen.
  ASSERT_TRUE(core.accept_setpoint(at(0, 0, 1), t));
  for (int i = 0; i < 10; ++i, t += ms(10)) {
    core.on_pose(Vector3d::Zero(), kLevel, Vector3d::Zero(), true, t, t);
    for (int k = 0; k < 5; ++k) core.on_attitude(kLevel, Vector3d::Zero(), t + ms(2 * k));
  }
  EXPECT_GT(core.poses_frozen(), 0u);
  EXPECT_EQ(core.mode(), controller::Mode::Failsafe);
  EXPECT_TRUE(contains(core.mode_reason(), "frozen since")) << core.mode_reason();
}

// An ideal simulated hover settles where every sensor repeats: that is a still vehicle, not a
// stuck bridge. The same pose while the IMU moves is frozen.
TEST(ControllerCore, AStillHoverIsNotFrozenButARepeatWhileTheImuMovesIs) {
  Flight f;
  f.run_for(4.0);
  ASSERT_EQ(f.core.mode(), controller::Mode::Flying);
  const Vector3d g(0.0, 0.0, f.profile.pbc.gravity);
  uint64_t t = f.now_ns;
  // One pose, then five IMU samples.
  auto step = [&](const Vector3d& p, const Quaterniond& q, const Vector3d& accel) {
    f.core.on_pose(p, kLevel, Vector3d::Zero(), true, t, t);
    for (int k = 0; k < 5; ++k) f.core.on_attitude(q, Vector3d::Zero(), t + ms(2 * k), accel);
    t += ms(10);
  };
  const Vector3d p0(0.0, 0.0, 0.999), p1(0.0, 0.0, 1.0), p2(0.0, 0.0, 1.001), p3(0.0, 0.0, 1.002),
      p4(0.0, 0.0, 1.003);
  step(p0, kLevel, g);  // the IMU's first still sample differs from the flight's last one
  // The fixed point of a noise-free simulation: the specific force changes in its last bits only.
  for (int i = 0; i < 100; ++i) step(p1, kLevel, g + Vector3d(0, 0, 1e-14 * (i % 3)));
  EXPECT_EQ(f.core.poses_frozen(), 0u);
  EXPECT_EQ(f.core.mode(), controller::Mode::Flying) << f.core.mode_reason();
  // The IMU says the vehicle moves while the pose repeats: a tilt, a vertical acceleration.
  step(p1, Quaterniond(Eigen::AngleAxisd(0.01, Vector3d::UnitX())), g);
  step(p1, kLevel, g);
  EXPECT_EQ(f.core.poses_frozen(), 1u);
  step(p2, kLevel, g);
  step(p2, kLevel, 1.1 * g);
  step(p2, kLevel, 1.1 * g);
  EXPECT_EQ(f.core.poses_frozen(), 2u);
  // Without a specific force the IMU cannot say the vehicle is still: a repeat is frozen.
  step(p3, kLevel, g);
  step(p4, kLevel, g);
  step(p4, kLevel, Vector3d(NAN, NAN, NAN));
  step(p4, kLevel, Vector3d(NAN, NAN, NAN));
  EXPECT_EQ(f.core.poses_frozen(), 3u);
  EXPECT_EQ(f.core.mode(), controller::Mode::Flying) << f.core.mode_reason();
}
