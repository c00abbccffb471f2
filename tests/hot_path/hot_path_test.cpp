// The steady-state loops of a realtime flight allocate nothing (issue 13, "no allocation in the
// steady-state loops"): what pf-controller runs per IMU sample and per pose, and what pf-plant
// and pf-mocap run per step and per frame, each warmed up for a simulated second first and then
// counted over ten more.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "control/pbc_config.hpp"
#include "controller/controller_core.hpp"
#include "controller/setpoint_mux.hpp"
#include "sim/command_latency.hpp"
#include "sim/delay_line.hpp"
#include "sim/measurement.hpp"
#include "sim/periodic_schedule.hpp"
#include "sim/sim_vehicle.hpp"
#include "support/msg_convert.hpp"
#include "support/vehicle_status_message.hpp"
#include "vehicle/vehicle.hpp"

using Eigen::Quaterniond;
using Eigen::Vector3d;
using pf::test::AllocationScope;

namespace {

constexpr uint64_t kPeriodNs = 1'000'000;  // 1 kHz, the rate of tools/bench-latency
constexpr uint64_t kWarmUpSteps = 1'000;
constexpr uint64_t kCountedSteps = 10'000;

const pf::control::ControllerProfile& lab() {
  static const pf::control::ControllerProfile profile = pf::control::load_profile("lab");
  return profile;
}

// A hover near the set-point that keeps moving a little, so no step repeats the one before.
Vector3d wobble(uint64_t i, double amplitude) {
  const double s = static_cast<double>(i % 1000) * 1e-3;
  return Vector3d(amplitude * s, -amplitude * s, 1.0 + 0.5 * amplitude * s);
}
Quaterniond tilt(uint64_t i) {
  return Quaterniond(Eigen::AngleAxisd(1e-3 * static_cast<double>(i % 100), Vector3d::UnitX()));
}

// Where a result goes so that the computation of it cannot be dropped.
volatile double g_kept = 0.0;
void keep(double value) { g_kept = value; }

pf::control::Reference hover_reference() {
  pf::control::Reference r;
  r.position = Vector3d(0, 0, 1);
  return r;
}

}  // namespace

TEST(AllocationCounter, SeesWhatThisThreadAllocates) {
  // Without this, every "allocates nothing" below would pass with a counter that never counts.
  AllocationScope scope;
  std::string text(100, 'x');
  std::vector<double> values(10);
  EXPECT_GE(scope.count(), 2u) << text.size() << values.size();
}

// pf-controller in realtime: per IMU sample the watchdog and the attitude loop, per pose (100 Hz)
// the set-point mux and the position loop, and the mission's set-point re-sent every second; the
// command message it fills.
TEST(HotPath, TheControllerFlyingAHoverAllocatesNothing) {
  pf::controller::ControllerCore core(lab());
  pf::controller::SetpointMux mux({}, 1'500'000'000);
  const std::string kPilot = "joystick-of-the-safety-pilot";
  const Vector3d specific_force(0, 0, lab().pbc.gravity);
  uint64_t now = 0;
  uint64_t mux_version = 0;
  auto step = [&](uint64_t i) {
    if (i % 1000 == 0) {
      // Two sources, the owner's name past the small-string buffer: choosing it copies nothing.
      mux.offer("mission", 0, false, hover_reference(), now);
      mux.offer(kPilot, 1, false, hover_reference(), now);
    }
    if (i % 10 == 0) {
      if (const auto reference = mux.update(now); reference && mux.version() != mux_version) {
        mux_version = mux.version();
        core.accept_setpoint(*reference, mux.owner_received_ns());
      }
      core.on_pose(wobble(i, 0.01), tilt(i), wobble(i, 0.001), true, now, now);
    }
    const auto out = core.on_attitude(tilt(i), wobble(i, 0.01), now, specific_force);
    ASSERT_TRUE(out.has_value());
    pf::msg::ActuatorCommand command;  // as pf-controller fills it
    command.stamp_ns(now);
    command.seq(i);
    command.thrust(out->thrust);
    command.torque_body(pf::service::to_array(out->torque_body));
    command.controller_mode(static_cast<uint8_t>(core.mode()));
    command.inputs_fresh(core.inputs_fresh(now));
    keep(command.thrust());
    now += kPeriodNs;
  };
  uint64_t i = 0;
  for (; i < kWarmUpSteps; ++i) {
    step(i);
    if (i == 20) {
      ASSERT_TRUE(core.arm(now)) << core.mode_reason();
    }
  }
  ASSERT_EQ(core.mode(), pf::controller::Mode::Flying) << core.mode_reason();
  ASSERT_EQ(mux.owner(), kPilot);
  AllocationScope scope;
  for (; i < kWarmUpSteps + kCountedSteps; ++i) step(i);
  EXPECT_EQ(scope.count(), 0u) << "allocations in " << kCountedSteps << " controller steps";
  EXPECT_EQ(core.mode(), pf::controller::Mode::Flying) << core.mode_reason();
}

// pf-plant in realtime, armed and flying: per step the staleness check, one command through the
// vehicle's safety base, the RK4 step, the status the plant publishes from (into the buffer it
// keeps) and its message, the IMU model and the latency histogram; its period schedule.
TEST(HotPath, TheArmedSimulatedVehicleAllocatesNothingPerStep) {
  pf::vehicle::SafetyConfig safety;
  safety.command_timeout_s = 0.005;
  safety.command_late_s = 0.0025;
  pf::sim::PlantConfig plant;
  plant.vehicle = {lab().pbc.mass_kg, lab().pbc.gravity, lab().pbc.inertia_diag};
  plant.substeps = 4;
  pf::sim::RigidBodyState initial;
  initial.position = Vector3d(0, 0, 1);
  pf::sim::SimVehicle vehicle(safety, plant, initial);
  pf::sim::ImuMeasurementModel imu(pf::sim::NoiseConfig::paper(), 7);
  pf::sim::CommandLatency latency(kPeriodNs);
  pf::sim::PeriodicSchedule schedule(std::chrono::nanoseconds(kPeriodNs), std::chrono::steady_clock::now());
  pf::vehicle::VehicleStatus status;
  const double weight = plant.vehicle.mass_kg * plant.vehicle.gravity;

  uint64_t now = 0;
  auto command = [&](uint64_t i) {
    pf::vehicle::Command c;
    c.state_stamp_ns = now;
    c.thrust = weight * (1.0 + 1e-3 * (static_cast<double>(i % 7) - 3.0));
    c.torque_body = Vector3d(1e-6 * (static_cast<double>(i % 5) - 2.0), 0, 0);
    c.controller_ready = true;
    return c;
  };
  vehicle.submit(command(0), now);  // seen while disarmed: what makes the ARM acceptable
  ASSERT_TRUE(vehicle.control(pf::vehicle::ControlAction::Arm, "pf-launch", now).accepted);
  auto step = [&](uint64_t i) {
    vehicle.tick(now);
    latency.published(now, static_cast<int64_t>(now));
    keep(imu.measure(vehicle.plant().state()).omega_body.x());
    ASSERT_TRUE(pf::vehicle::accepted(vehicle.submit(command(i), now)));
    latency.answered(now, static_cast<int64_t>(now + 80'000));
    vehicle.step(1e-9 * static_cast<double>(kPeriodNs));
    vehicle.fill_status(status, now);
    keep(static_cast<double>(pf::service::to_status_message(status, 1, now).commands_accepted()));
    schedule.advance(schedule.due());
    now += kPeriodNs;
  };
  uint64_t i = 0;
  for (; i < kWarmUpSteps; ++i) step(i);
  ASSERT_EQ(status.arming, pf::vehicle::Arming::Armed) << status.reason;
  ASSERT_TRUE(status.motors_on) << status.reason;
  ASSERT_GT(status.reason.size(), 15u) << "a reason this short would not test the buffer: " << status.reason;
  AllocationScope scope;
  for (; i < kWarmUpSteps + kCountedSteps; ++i) step(i);
  EXPECT_EQ(scope.count(), 0u) << "allocations in " << kCountedSteps << " vehicle steps";
  EXPECT_FALSE(vehicle.plant().diverged()) << vehicle.plant().divergence_reason();
  EXPECT_TRUE(status.motors_on) << status.reason;
  EXPECT_EQ(latency.summary().answered, kWarmUpSteps + kCountedSteps);
}

TEST(DelayLine, GivesSamplesBackInTheirOrderWhileItGrowsAndWraps) {
  pf::sim::DelayLine<int> line;
  int pushed = 0, taken = 0;
  // Fill to 1, 2, ... 40 waiting samples, taking all but a few back each round, so the ring
  // grows while its head is anywhere and wraps many times.
  for (int round = 1; round <= 40; ++round) {
    for (int k = 0; k < round; ++k) line.push_back(pushed++);
    ASSERT_EQ(line.size(), static_cast<std::size_t>(pushed - taken));
    while (line.size() > static_cast<std::size_t>(round % 3)) {
      ASSERT_EQ(line.front(), taken) << "round " << round;
      line.pop_front();
      ++taken;
    }
  }
  while (!line.empty()) {
    ASSERT_EQ(line.front(), taken++);
    line.pop_front();
  }
  EXPECT_EQ(taken, pushed);
}

// pf-mocap's simulated source per truth sample, with 10 ms of latency at 1 kHz: the truth held
// back, and at each frame the measurement model of it.
TEST(HotPath, TheSimulatedMocapsLatencyAndMeasurementAllocateNothing) {
  pf::sim::DelayLine<pf::msg::SimTruth> history;
  pf::sim::MocapMeasurementModel mocap(pf::sim::NoiseConfig::paper(), 11);
  constexpr uint64_t kLatencyNs = 10'000'000;
  auto step = [&](uint64_t i) {
    pf::msg::SimTruth truth;
    truth.stamp_ns(i * kPeriodNs);
    truth.position(pf::service::to_array(wobble(i, 0.01)));
    history.push_back(truth);
    while (history.front().stamp_ns() + kLatencyNs < truth.stamp_ns()) history.pop_front();
    if (i % 10 != 0 || history.front().stamp_ns() + kLatencyNs != truth.stamp_ns()) return;
    pf::sim::RigidBodyState measured;
    measured.position = pf::service::to_eigen(history.front().position());
    measured.orientation = tilt(i);
    keep(mocap.measure(measured).position.x());
  };
  uint64_t i = 0;
  for (; i < kWarmUpSteps; ++i) step(i);
  ASSERT_EQ(history.size(), kLatencyNs / kPeriodNs + 1);
  AllocationScope scope;
  for (; i < kWarmUpSteps + kCountedSteps; ++i) step(i);
  EXPECT_EQ(scope.count(), 0u) << "allocations in " << kCountedSteps << " truth samples";
}

// The status strings are cut to their IDL bounds by the message itself, not by a copy.
TEST(HotPath, AVehicleStatusMessageTakesLongReasonsCutToTheirBounds) {
  pf::vehicle::VehicleStatus status;
  status.reason = std::string(300, 'r');
  status.not_armable = std::string(200, 'n');
  status.last_control_sender = std::string(100, 's');
  AllocationScope scope;
  const pf::msg::VehicleStatus m = pf::service::to_status_message(status, 3, 42);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(m.reason().to_string(), std::string(160, 'r'));
  EXPECT_EQ(m.not_armable().to_string(), std::string(160, 'n'));
  EXPECT_EQ(m.last_control_sender().to_string(), std::string(64, 's'));
  EXPECT_EQ(m.vehicle_id(), 3u);
  EXPECT_EQ(m.stamp_ns(), 42u);
}
