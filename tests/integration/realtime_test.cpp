// Real-time mode: the plant paces itself on the wall clock and never waits; the stack still holds
// a set-point. Asserts on the recorded truth, not on timing.
#include <gtest/gtest.h>

#include "stack_harness.hpp"
#include "tools/flight_report/csv_table.hpp"

using namespace pf::test;

// The vehicle starts on the ground, is armed by the launch file's `arm:` once the controller is
// ready, takes off and then holds the hover set-point.
TEST(StackRealtime, ArmedTakesOffAndHoldsTheSetpointWithinTenCentimetres) {
  const auto dir = fresh_dir("realtime");
  write_file(dir / "launch.yaml",
             "name: realtime\n"
             "arm: {when: ready, timeout_s: 30}\n"
             "processes:\n"
             "  - name: logger\n    exec: pf-logger\n    args: [\"--clock\", \"realtime\"]\n"
             "  - name: controller\n    exec: pf-controller\n    args: [\"--clock\", \"realtime\", \"--profile\", \"lab\"]\n"
             "  - name: mocap\n    exec: pf-mocap\n    args: [\"--clock\", \"realtime\", \"--profile\", \"lab\"]\n"
             "  - name: setpoint\n    exec: pf-setpoint\n    args: [\"--clock\", \"realtime\", \"--mission\", \"hover\"]\n"
             "  - name: plant\n    exec: pf-plant\n    required: true\n"
             "    args: [\"--clock\", \"realtime\", \"--profile\", \"lab\", \"--duration\", \"16\"]\n");
  const auto r = launch((dir / "launch.yaml").string(), dir / "run", 126);
  ASSERT_EQ(r.exit_code, 0) << read_file(dir / "run.launch.err") << read_file(dir / "run" / "plant.log");
  EXPECT_NE(read_file(dir / "run" / "arm.log").find("armed"), std::string::npos) << read_file(dir / "run" / "arm.log");

  const auto truth = pf::report::CsvTable::load((dir / "run" / "logger" / "pf_sim_truth.csv").string());
  const auto x = truth.column("position_x"), y = truth.column("position_y"), z = truth.column("position_z"),
             stamp = truth.column("stamp_ns");
  auto distance = [&](std::size_t i) {
    const double ex = truth.number(i, x), ey = truth.number(i, y), ez = truth.number(i, z) - 1.0;
    return std::sqrt(ex * ex + ey * ey + ez * ez);
  };
  std::size_t arrived = truth.rows();
  for (std::size_t i = 0; i < truth.rows() && arrived == truth.rows(); ++i) {
    if (distance(i) < 0.05) arrived = i;
  }
  ASSERT_LT(arrived, truth.rows()) << "the vehicle never reached the set-point";
  double worst = 0.0;
  for (std::size_t i = arrived; i < truth.rows(); ++i) worst = std::max(worst, distance(i));
  const double held_s = 1e-9 * static_cast<double>(truth.integer(truth.rows() - 1, stamp) - truth.integer(arrived, stamp));
  EXPECT_GE(held_s, 6.0) << "held the set-point for less than 6 s of the 16 s run";
  EXPECT_LT(worst, 0.1) << "largest distance from the set-point once there [m]";
}
