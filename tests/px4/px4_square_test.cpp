// The square flown through pf-px4-bridge + pf-px4-emulator against the direct simulation (pf-plant)
// in the same run and conditions: per-axis IAE within 5 %, no tilt above the profile's limit. Run
// alone (RUN_SERIAL): a 5 % comparison of two realtime flights must not share the cores with other
// realtime tests. DDS domains 221..222.
#include <gtest/gtest.h>

#include "px4_flight.hpp"

namespace pf::test::px4 {
namespace {

// A square that starts once the vehicle hovers: hold (0, 0, 1) for 8 s, then a 1 m corner every 4 s.
constexpr const char* kSquareMission =
    "name: late-square\nduration_s: 26\nwaypoints:\n  - {t: 0, position: [0, 0, 1]}\n"
    "  - {t: 8, position: [1, 0, 1]}\n  - {t: 12, position: [1, 1, 1]}\n  - {t: 16, position: [0, 1, 1]}\n"
    "  - {t: 20, position: [0, 0, 1]}\n";

// Per-axis IAE [m s] of the position error, from the first status with the first corner in force,
// over 16 s; and the largest tilt of the recorded truth over the same window.
struct SquareResult {
  std::array<double, 3> iae{NAN, NAN, NAN};
  double max_tilt_deg = NAN;
  uint64_t saturated_steps = 0;  // PX4 flights: steps with a motor clipped (the emulator's report)
};

SquareResult square_result(const CsvTable& status, const CsvTable& truth) {
  SquareResult out;
  const auto c_stamp = status.column("stamp_ns"), c_x = status.column("reference_position_x");
  const std::array<std::size_t, 3> c_e = {status.column("position_error_x"),
                                          status.column("position_error_y"),
                                          status.column("position_error_z")};
  std::optional<uint64_t> start, previous;
  std::array<double, 3> iae{0.0, 0.0, 0.0};
  uint64_t end_ns = 0;
  for (std::size_t i = 0; i < status.rows(); ++i) {
    const uint64_t t = status.integer(i, c_stamp);
    if (!start && status.number(i, c_x) == 1.0) start = t;
    if (!start) continue;
    if (t > *start + 16'000'000'000ull) break;
    if (previous && t > *previous)
      for (int a = 0; a < 3; ++a)
        iae[a] += std::abs(status.number(i, c_e[a])) * static_cast<double>(t - *previous) * 1e-9;
    previous = t;
    end_ns = t;
  }
  if (!start) return out;
  out.iae = iae;
  double tilt = 0.0;
  const auto t_stamp = truth.column("stamp_ns");
  const std::array<std::size_t, 4> c_q = {truth.column("orientation_w"), truth.column("orientation_x"),
                                          truth.column("orientation_y"), truth.column("orientation_z")};
  for (std::size_t i = 0; i < truth.rows(); ++i) {
    const uint64_t t = truth.integer(i, t_stamp);
    if (t < *start || t > end_ns) continue;
    tilt = std::max(tilt, tilt_deg({truth.number(i, c_q[0]), truth.number(i, c_q[1]), truth.number(i, c_q[2]),
                                    truth.number(i, c_q[3])}));
  }
  out.max_tilt_deg = tilt;
  return out;
}

template <class Flight>
SquareResult fly_square(Flight& flight) {
  flight.start_and_arm();
  if (::testing::Test::HasFatalFailure()) return {};
  auto& obs = flight.observer();
  const bool started = obs.wait_for(
      [](const Snapshot& s) { return s.controller && s.controller->reference_position()[0] == 1.0; },
      Seconds(60));
  EXPECT_TRUE(started) << "the square never started";
  const bool back = started && obs.wait_for(
                                   [](const Snapshot& s) {
                                     return s.controller && s.controller->reference_position()[0] == 0.0 &&
                                            s.controller->reference_position()[1] == 0.0 &&
                                            s.setpoint_changed_at &&
                                            Clock::now() - *s.setpoint_changed_at > Seconds(3.5);
                                   },
                                   Seconds(60));
  EXPECT_TRUE(back) << "the square was not flown to its end";
  EXPECT_TRUE(flight.stack().dead().empty());
  flight.stop();
  SquareResult result =
      square_result(flight.table("pf_controller_status.csv"), flight.table("pf_sim_truth.csv"));
  if constexpr (std::is_same_v<Flight, Px4Flight>)
    result.saturated_steps = flight.report()["vehicle"]["saturated_steps"].template get<uint64_t>();
  return result;
}

// The sim backend in the same conditions: pf-plant instead of bridge + emulator.
class SimFlight {
 public:
  SimFlight(int domain, const std::string& mission) : dir_(fresh_dir("px4-square-sim")), observer_(domain) {
    write_file(dir_ / "controller.yaml", kControllerConfig);
    StackOptions o;
    o.dir = dir_;
    o.bin_dir = std::filesystem::path(bin(""));
    o.domain = domain;
    o.mission = mission;
    o.controller_config = (dir_ / "controller.yaml").string();
    o.plant_duration_s = kDurationS;
    stack_ = std::make_unique<RealtimeStack>(o);
  }
  ~SimFlight() { stack_->stop_all(Seconds(10.0)); }
  void start_and_arm() {
    std::string error;
    ASSERT_TRUE(stack_->start_all(&error)) << error;
    std::string out;
    ASSERT_EQ(stack_->arm(60.0, &out), 0) << out;
  }
  void stop() {
    for (const auto& [service, st] : stack_->stop_all(Seconds(20.0)))
      EXPECT_TRUE(exited_zero(st)) << name(service) << ": " << describe_status(st);
  }
  CsvTable table(const std::string& file) const {
    return CsvTable::load((dir_ / "logger-1" / file).string());
  }
  Observer& observer() { return observer_; }
  RealtimeStack& stack() { return *stack_; }

 private:
  std::filesystem::path dir_;
  Observer observer_;
  std::unique_ptr<RealtimeStack> stack_;
};

TEST(Px4Flight, SquareThroughBridgeAndEmulatorTracksLikeTheSimBackend) {
  const auto mission_dir = fresh_dir("px4-square-mission");
  write_file(mission_dir / "late_square.yaml", kSquareMission);
  const std::string mission = (mission_dir / "late_square.yaml").string();
  SquareResult sim, px4;
  {
    SimFlight flight(221, mission);
    sim = fly_square(flight);
  }
  {
    // The direct simulation has no motors: it applies whatever the controller asks. At the corners
    // the lab profile asks for up to 1 N m with 9 N of thrust, which the shipped airframe's motors
    // (4 x 2.5 N at 0.18 m) cannot all give, and the clipped thrust shows in z. So that the two
    // flights differ only by the bridge and the emulated PX4, both sides get an airframe whose
    // motors cover that envelope (same constants in both configs: the bridge normalises with
    // them, the emulator's allocation undoes it).
    const std::string airframe = "{arm_length_m: 0.4, max_thrust_per_rotor_n: 6.0, yaw_moment_ratio_m: 0.02}";
    Px4Flight::Options o;
    o.mission = mission;
    o.bridge_yaml =
        "airframe: " + airframe + "\nsafety: {command_timeout_s: 0.2, disarm_after_stale_s: 1.0}\n";
    o.emulator_yaml = "airframe: {arm_length_m: 0.4, rotor_max_thrust_n: 6.0, yaw_moment_ratio_m: 0.02}\n";
    Px4Flight flight("square", 222, o);
    px4 = fly_square(flight);
  }
  const char* axes = "xyz";
  for (int a = 0; a < 3; ++a) {
    std::cout << "square IAE " << axes[a] << ": sim " << sim.iae[a] << " m s, px4 " << px4.iae[a] << " m s ("
              << 100.0 * (px4.iae[a] / sim.iae[a] - 1.0) << " %)\n";
  }
  std::cout << "motor saturation in the PX4 flight: " << px4.saturated_steps << " steps\n";
  std::cout << "max tilt: sim " << sim.max_tilt_deg << " deg, px4 " << px4.max_tilt_deg
            << " deg (limit 60)\n";
  for (int a = 0; a < 3; ++a) {
    ASSERT_TRUE(std::isfinite(sim.iae[a]) && std::isfinite(px4.iae[a]));
    EXPECT_NEAR(px4.iae[a] / sim.iae[a], 1.0, 0.05) << axes[a];
  }
  EXPECT_LT(px4.max_tilt_deg, 60.0);
  EXPECT_EQ(px4.saturated_steps, 0u) << "the comparison assumes motors that never clip";
}

}  // namespace
}  // namespace pf::test::px4
