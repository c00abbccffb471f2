// Fault injection in lockstep: each input of the loop is lost at t = 5 s of a hover at 1 m, in
// simulated time, so every run detects it at the same step. Everything is asserted on the
// recording (RUN_DIR/logger/*.csv) and the plant's log, never on wall-clock timing.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <regex>

#include "stack_harness.hpp"
#include "tools/flight_report/csv_table.hpp"

using namespace pf::test;
using pf::report::CsvTable;

namespace {

constexpr double kFaultAt = 5.0;           // [s] simulated
constexpr double kPosePeriod = 0.01;       // lab profile: position loop and mocap at 100 Hz
constexpr double kImuPeriod = 0.002;       // attitude loop and plant at 500 Hz
constexpr double kDescentSpeed = 0.3;      // services/controller defaults
constexpr double kCommandTimeout = 0.005;  // plant config below: 2.5 command periods
constexpr uint8_t kFailsafe = 2, kFlying = 1;

double seconds(uint64_t ns) { return static_cast<double>(ns) * 1e-9; }

struct Flight {
  std::filesystem::path run;
  CsvTable truth, command, status, vehicle, pose, imu, setpoint;
  std::string plant_log;
  CsvTable table(const char* name) const { return CsvTable::load((run / "logger" / name).string()); }
};

Flight fly(const std::string& name, int domain, std::vector<std::string> vars) {
  const auto dir = fresh_dir("fault-" + name);
  write_file(dir / "plant.yaml", "safety: {command_timeout_s: " + std::to_string(kCommandTimeout) +
                                     ", disarm_after_stale_s: 0.5}\n");
  vars.push_back("plant_config=" + (dir / "plant.yaml").string());
  const auto launched = launch(source("tests/faults/hover_faults.yaml"), dir / "run", domain, vars);
  EXPECT_EQ(launched.exit_code, 0) << read_file(dir / "run.launch.err")
                                   << read_file(dir / "run" / "plant.log");
  auto load = [&](const char* file) { return CsvTable::load((dir / "run" / "logger" / file).string()); };
  return {dir / "run",
          load("pf_sim_truth.csv"),
          load("pf_vehicle_command.csv"),
          load("pf_controller_status.csv"),
          load("pf_vehicle_status.csv"),
          load("pf_mocap_pose.csv"),
          load("pf_vehicle_imu.csv"),
          load("pf_setpoint.csv"),
          read_file(dir / "run" / "plant.log")};
}

// Tilt of body z from world z [deg], from a (w, x, y, z) quaternion.
double tilt_deg(double x, double y) {
  return std::acos(std::clamp(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0)) * 180.0 / M_PI;
}

// Stamp [s] of the first command the controller sent in this mode, at or after `from_s`.
double first_command_in_mode(const CsvTable& command, uint8_t mode, double from_s) {
  const auto stamp = command.column("stamp_ns"), m = command.column("controller_mode");
  for (std::size_t i = 0; i < command.rows(); ++i) {
    if (seconds(command.integer(i, stamp)) >= from_s && command.integer(i, m) == mode)
      return seconds(command.integer(i, stamp));
  }
  return INFINITY;
}

double last_stamp(const CsvTable& t) {
  return t.rows() ? seconds(t.integer(t.rows() - 1, t.column("stamp_ns"))) : -1.0;
}

// Every touchdown speed the plant logged.
std::vector<double> touchdowns(const std::string& plant_log) {
  std::vector<double> out;
  const std::regex line(R"(touchdown at t = ([0-9.]+) s, ([0-9.]+) m/s)");
  for (auto it = std::sregex_iterator(plant_log.begin(), plant_log.end(), line); it != std::sregex_iterator();
       ++it) {
    out.push_back(std::stod((*it)[2]));
  }
  return out;
}

// The vehicle is hovering near 1 m when the fault strikes.
void expect_hovering_at_fault(const Flight& f) {
  const auto stamp = f.truth.column("stamp_ns"), z = f.truth.column("position_z");
  for (std::size_t i = 0; i < f.truth.rows(); ++i) {
    if (seconds(f.truth.integer(i, stamp)) >= kFaultAt) {
      EXPECT_NEAR(f.truth.number(i, z), 1.0, 0.05) << "not hovering at the fault";
      return;
    }
  }
  ADD_FAILURE() << "no truth at the fault time";
}

// Pose gone: FAILSAFE within 3 pose periods, a level descent slower than the configured speed
// + 0.2 m/s, touchdown, motors off.
void expect_failsafe_descent(const Flight& f, const std::string& reason) {
  expect_hovering_at_fault(f);
  const double detected = first_command_in_mode(f.command, kFailsafe, 0.0);
  EXPECT_GE(detected, kFaultAt) << "failsafe before the fault";
  EXPECT_LE(detected - kFaultAt, 3 * kPosePeriod + 1e-9) << "detection took " << detected - kFaultAt << " s";
  bool reason_recorded = false;
  const auto mode = f.status.column("mode");
  const auto why = f.status.column("mode_reason");
  (void)why;
  for (std::size_t i = 0; i < f.status.rows(); ++i)
    reason_recorded = reason_recorded || f.status.integer(i, mode) == kFailsafe;
  EXPECT_TRUE(reason_recorded) << "no FAILSAFE controller status recorded";
  const std::string status_text = read_file(f.run / "logger" / "pf_controller_status.csv");
  EXPECT_NE(status_text.find(reason), std::string::npos)
      << "reason '" << reason << "' not in the recorded status";

  const auto stamp = f.truth.column("stamp_ns"), vz = f.truth.column("velocity_z"),
             z = f.truth.column("position_z"), qx = f.truth.column("orientation_x"),
             qy = f.truth.column("orientation_y"), thrust = f.truth.column("thrust");
  double worst_tilt = 0.0, fastest_descent = 0.0;
  for (std::size_t i = 0; i < f.truth.rows(); ++i) {
    if (seconds(f.truth.integer(i, stamp)) < kFaultAt) continue;
    worst_tilt = std::max(worst_tilt, tilt_deg(f.truth.number(i, qx), f.truth.number(i, qy)));
    fastest_descent = std::max(fastest_descent, -f.truth.number(i, vz));
  }
  EXPECT_LT(worst_tilt, 30.0);
  EXPECT_LT(fastest_descent, kDescentSpeed + 0.2);
  const auto landings = touchdowns(f.plant_log);
  ASSERT_EQ(landings.size(), 1u) << f.plant_log;
  EXPECT_LT(landings[0], kDescentSpeed + 0.2);
  const std::size_t last = f.truth.rows() - 1;
  EXPECT_EQ(f.truth.number(last, z), 0.0) << "not on the ground at the end";
  EXPECT_EQ(f.truth.number(last, thrust), 0.0) << "motors still on after the touchdown";
}

// The vehicle cuts the motors itself within its timeout once commands stop after `last_s`.
void expect_vehicle_cut(const Flight& f, double last_s) {
  const auto stamp = f.truth.column("stamp_ns"), thrust = f.truth.column("thrust");
  // The step whose command age first exceeds the timeout applies zero; its result is the truth
  // one period later.
  const double cut_by = last_s + kCommandTimeout + 2 * kImuPeriod + 1e-9;
  double first_zero = INFINITY;
  for (std::size_t i = 0; i < f.truth.rows(); ++i) {
    const double t = seconds(f.truth.integer(i, stamp));
    if (t <= last_s) continue;
    if (f.truth.number(i, thrust) == 0.0 && first_zero == INFINITY) first_zero = t;
    if (t >= cut_by) {
      EXPECT_EQ(f.truth.number(i, thrust), 0.0) << "thrust at t = " << t;
    }
  }
  EXPECT_LE(first_zero - last_s, 3 * kImuPeriod + kImuPeriod + 1e-9)
      << "cut " << first_zero - last_s << " s after the last command";
  const std::string vehicle_text = read_file(f.run / "logger" / "pf_vehicle_status.csv");
  EXPECT_NE(vehicle_text.find("motors cut"), std::string::npos);
  EXPECT_NE(vehicle_text.find("disarmed, a new ARM is needed"), std::string::npos);
  EXPECT_EQ(f.vehicle.integer(f.vehicle.rows() - 1, f.vehicle.column("arming")), 0u)
      << "still armed at the end";
  EXPECT_EQ(f.truth.number(f.truth.rows() - 1, f.truth.column("position_z")), 0.0)
      << "fell, so ends on the ground";
}

// ControllerStatus.attitude_error is 2 ln(q (x) q_d*) of its step: recomputed here from the
// recorded IMU attitude of the same stamp and the status's own q_desired (short way: w >= 0).
void expect_attitude_error_is_two_ln(const Flight& f) {
  std::map<uint64_t, std::array<double, 4>> imu_q;
  const auto is = f.imu.column("stamp_ns");
  const char* q_names[] = {"orientation_w", "orientation_x", "orientation_y", "orientation_z"};
  for (std::size_t i = 0; i < f.imu.rows(); ++i) {
    std::array<double, 4> q;
    for (int k = 0; k < 4; ++k) q[k] = f.imu.number(i, f.imu.column(q_names[k]));
    imu_q[f.imu.integer(i, is)] = q;
  }
  const auto ss = f.status.column("stamp_ns");
  const char* qd_names[] = {"q_desired_w", "q_desired_x", "q_desired_y", "q_desired_z"};
  const char* e_names[] = {"attitude_error_x", "attitude_error_y", "attitude_error_z"};
  std::size_t compared = 0;
  double largest = 0.0;
  for (std::size_t i = 0; i < f.status.rows(); ++i) {
    const auto it = imu_q.find(f.status.integer(i, ss));
    if (it == imu_q.end() || f.status.integer(i, f.status.column("mode")) != kFlying) continue;
    const auto& q = it->second;
    double d[4];
    for (int k = 0; k < 4; ++k) d[k] = f.status.number(i, f.status.column(qd_names[k]));
    // q (x) conj(d), Hamilton, scalar first.
    double w = q[0] * d[0] + q[1] * d[1] + q[2] * d[2] + q[3] * d[3];
    double x = -q[0] * d[1] + q[1] * d[0] - q[2] * d[3] + q[3] * d[2];
    double y = -q[0] * d[2] + q[1] * d[3] + q[2] * d[0] - q[3] * d[1];
    double z = -q[0] * d[3] - q[1] * d[2] + q[2] * d[1] + q[3] * d[0];
    if (w < 0) w = -w, x = -x, y = -y, z = -z;
    const double n = std::sqrt(x * x + y * y + z * z);
    const double scale = n > 0 ? 2.0 * std::atan2(n, w) / n : 2.0;
    const double expected[3] = {scale * x, scale * y, scale * z};
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(f.status.number(i, f.status.column(e_names[k])), expected[k], 1e-9) << "status row " << i;
      largest = std::max(largest, std::abs(expected[k]));
    }
    ++compared;
  }
  EXPECT_GT(compared, 500u);
  EXPECT_GT(largest, 1e-3) << "a flight whose attitude error is never visible cannot test it";
}

}  // namespace

TEST(FaultLockstep, PoseStreamStopsDescendsAndLands) {
  const Flight f = fly("pose-stop", 176, {"mocap_fault=stop@5"});
  EXPECT_LT(last_stamp(f.pose), kFaultAt);
  expect_failsafe_descent(f, "pose lost");
}

TEST(FaultLockstep, PoseStreamFreezesDescendsAndLands) {
  const Flight f = fly("pose-freeze", 177, {"mocap_fault=freeze@5"});
  EXPECT_GT(last_stamp(f.pose), 9.0) << "frozen poses keep coming with new stamps";
  expect_failsafe_descent(f, "frozen");
}

TEST(FaultLockstep, PoseUntrackedDescendsAndLands) {
  const Flight f = fly("pose-untracked", 178, {"mocap_fault=untracked@5"});
  const auto valid = f.pose.column("tracking_valid");
  EXPECT_EQ(f.pose.integer(f.pose.rows() - 1, valid), 0u);
  expect_failsafe_descent(f, "pose lost");
}

TEST(FaultLockstep, ImuStreamStopsNoMoreCommandsAndTheVehicleCuts) {
  const Flight f = fly("imu-stop", 179, {"plant_fault=imu-stop@5"});
  expect_hovering_at_fault(f);
  const double last_imu = last_stamp(f.imu);
  EXPECT_LT(last_imu, kFaultAt);
  EXPECT_LE(last_stamp(f.command), last_imu) << "a command without an IMU sample";
  // The controller's watchdog says so within 3 IMU periods (recorded at that simulated time).
  const auto stamp = f.status.column("stamp_ns"), mode = f.status.column("mode");
  double detected = INFINITY;
  for (std::size_t i = 0; i < f.status.rows() && detected == INFINITY; ++i) {
    if (f.status.integer(i, mode) == kFailsafe) detected = seconds(f.status.integer(i, stamp));
  }
  EXPECT_LE(detected - last_imu, 3 * kImuPeriod + 1e-9)
      << "detected " << detected - last_imu << " s after the last IMU sample";
  EXPECT_NE(read_file(f.run / "logger" / "pf_controller_status.csv").find("IMU lost"), std::string::npos);
  expect_vehicle_cut(f, last_stamp(f.command));
}

TEST(FaultLockstep, CommandStreamStopsAndTheVehicleCuts) {
  const Flight f = fly("command-stop", 180, {"controller_fault=stop@5"});
  expect_hovering_at_fault(f);
  const double last_command = last_stamp(f.command);
  EXPECT_LT(last_command, kFaultAt);
  EXPECT_GT(last_command, kFaultAt - 2 * kImuPeriod);
  expect_vehicle_cut(f, last_command);
}

// The square, so the attitude loop has work to do: the set-point source stops at 7 s, after the
// second corner; the vehicle holds that corner.
TEST(FaultLockstep, SetpointsStopTheLastOneHolds) {
  const Flight f = fly("setpoint-stop", 181, {"setpoint_fault=stop@7", "mission=square"});
  const double last_setpoint = last_stamp(f.setpoint);
  EXPECT_LT(last_setpoint, 7.0);
  EXPECT_GE(last_setpoint, 5.0);
  const auto stamp = f.status.column("stamp_ns"), mode = f.status.column("mode");
  for (std::size_t i = 0; i < f.status.rows(); ++i) {
    if (seconds(f.status.integer(i, stamp)) > 0.1) {
      EXPECT_EQ(f.status.integer(i, mode), kFlying) << "row " << i;
    }
  }
  const std::string text = read_file(f.run / "logger" / "pf_controller_status.csv");
  EXPECT_NE(text.find("set-point stale"), std::string::npos);
  const auto x = f.truth.column("position_x"), y = f.truth.column("position_y"),
             z = f.truth.column("position_z");
  const std::size_t end = f.truth.rows() - 1;
  EXPECT_NEAR(f.truth.number(end, x), 1.0, 0.02) << "the last set-point (1, 0, 1) holds";
  EXPECT_NEAR(f.truth.number(end, y), 0.0, 0.02);
  EXPECT_NEAR(f.truth.number(end, z), 1.0, 0.02);
  EXPECT_TRUE(touchdowns(f.plant_log).empty());
  expect_attitude_error_is_two_ln(f);
}

// Determinism: the same seed (noise on, a frozen pose, a descent) gives the same recording, topic
// by topic, byte for byte. Health carries wall-clock stamps, and the clock topic may hold samples
// the plant re-sent to a slow peer; both are left out.
TEST(FaultLockstep, SameSeedGivesByteIdenticalRecordings) {
  const std::vector<std::string> vars = {"noise=paper", "seed=7", "mocap_fault=freeze@5"};
  const Flight a = fly("same-seed-a", 182, vars);
  const Flight b = fly("same-seed-b", 183, vars);
  for (const char* file : {"pf_sim_truth.csv", "pf_vehicle_imu.csv", "pf_mocap_pose.csv", "pf_setpoint.csv",
                           "pf_vehicle_command.csv", "pf_controller_status.csv", "pf_vehicle_status.csv"}) {
    const std::string ta = read_file(a.run / "logger" / file), tb = read_file(b.run / "logger" / file);
    EXPECT_GT(ta.size(), 100u) << file;
    EXPECT_TRUE(ta == tb) << file << " differs between two runs with the same seed";
  }
}
