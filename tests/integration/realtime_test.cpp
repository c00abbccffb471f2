// Real-time mode: the plant paces itself on the wall clock and never waits; the stack still holds
// a set-point. Asserts on the recorded truth, not on timing.
#include <gtest/gtest.h>

#include "stack_harness.hpp"
#include "tools/flight_report/csv_table.hpp"

using namespace pf::test;

TEST(StackRealtime, TenSecondFlightHoldsTheSetpointWithinTenCentimetres) {
  const auto dir = fresh_dir("realtime");
  write_file(dir / "plant.yaml", "initial: {position: [0, 0, 1]}\n");
  write_file(dir / "launch.yaml",
             "name: realtime\n"
             "processes:\n"
             "  - name: logger\n    exec: pf-logger\n"
             "  - name: controller\n    exec: pf-controller\n    args: [\"--clock\", \"realtime\", \"--profile\", \"lab\"]\n"
             "  - name: mocap\n    exec: pf-mocap\n    args: [\"--clock\", \"realtime\", \"--profile\", \"lab\"]\n"
             "  - name: setpoint\n    exec: pf-setpoint\n    args: [\"--clock\", \"realtime\", \"--mission\", \"hover\"]\n"
             "  - name: plant\n    exec: pf-plant\n    required: true\n    config: " + (dir / "plant.yaml").string() +
             "\n    args: [\"--clock\", \"realtime\", \"--profile\", \"lab\", \"--duration\", \"12\"]\n");
  const auto r = launch((dir / "launch.yaml").string(), dir / "run", 126);
  ASSERT_EQ(r.exit_code, 0) << read_file(dir / "run.launch.err") << read_file(dir / "run" / "plant.log");

  const auto truth = pf::report::CsvTable::load((dir / "run" / "logger" / "pf_sim_truth.csv").string());
  const auto thrust = truth.column("thrust"), x = truth.column("position_x"), y = truth.column("position_y"),
             z = truth.column("position_z"), stamp = truth.column("stamp_ns");
  std::size_t first_flying = truth.rows();
  for (std::size_t i = 0; i < truth.rows() && first_flying == truth.rows(); ++i) {
    if (truth.number(i, thrust) > 0.0) first_flying = i;
  }
  ASSERT_LT(first_flying, truth.rows()) << "the controller never commanded thrust";
  double worst = 0.0;
  for (std::size_t i = first_flying; i < truth.rows(); ++i) {
    const double ex = truth.number(i, x), ey = truth.number(i, y), ez = truth.number(i, z) - 1.0;
    worst = std::max(worst, std::sqrt(ex * ex + ey * ey + ez * ez));
  }
  const double flown_s = 1e-9 * static_cast<double>(truth.integer(truth.rows() - 1, stamp) - truth.integer(first_flying, stamp));
  EXPECT_GE(flown_s, 10.0) << "the closed loop flew for less than 10 s of the 12 s run";
  EXPECT_LT(worst, 0.1) << "largest distance from the set-point while flying [m]";
}
