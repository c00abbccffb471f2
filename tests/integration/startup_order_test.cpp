// The stack starts in any order: every service waits for the peers it needs instead of sleeping.
#include <gtest/gtest.h>

#include "stack_harness.hpp"

using namespace pf::test;

namespace {

struct Proc {
  const char* name;
  std::string yaml;
};

std::vector<Proc> processes() {
  const std::string src = PF_SOURCE_DIR;
  return {
      {"logger", "    exec: pf-logger\n    args: [\"--ready-topics\", \"pf/sim/truth,pf/vehicle/command,pf/mocap/pose,pf/setpoint\"]\n"},
      {"controller", "    exec: pf-controller\n    args: [\"--clock\", \"lockstep\", \"--profile\", \"lab\"]\n"},
      {"mocap", "    exec: pf-mocap\n    args: [\"--clock\", \"lockstep\", \"--profile\", \"lab\"]\n"},
      {"setpoint", "    exec: pf-setpoint\n    args: [\"--clock\", \"lockstep\", \"--mission\", \"square\"]\n"},
      {"plant", "    exec: pf-plant\n    required: true\n    args: [\"--clock\", \"lockstep\", \"--profile\", \"lab\", \"--duration\", \"6\", "
                "\"--wait-for\", \"pf-controller,pf-mocap,pf-setpoint,pf-logger\", \"--end-ack-from\", \"logger\"]\n"},
  };
}

void fly_in_order(const std::vector<Proc>& order, int domain, const std::string& name) {
  const auto dir = fresh_dir(name);
  std::string yaml = "name: " + name + "\nprocesses:\n";
  for (const auto& p : order) yaml += "  - name: " + std::string(p.name) + "\n" + p.yaml;
  write_file(dir / "launch.yaml", yaml);
  const auto r = launch((dir / "launch.yaml").string(), dir / "run", domain);
  ASSERT_EQ(r.exit_code, 0) << read_file(dir / "run.launch.err") << read_file(dir / "run" / "plant.log");
  const std::string truth = read_file(dir / "run" / "logger" / "pf_sim_truth.csv");
  EXPECT_EQ(std::count(truth.begin(), truth.end(), '\n'), 1 + 3001) << "header + steps 0..3000";
  const std::string commands = read_file(dir / "run" / "logger" / "pf_vehicle_command.csv");
  EXPECT_EQ(std::count(commands.begin(), commands.end(), '\n'), 1 + 3000);
}

}  // namespace

TEST(StackStartup, ControllerFirstPlantLast) {
  auto order = processes();
  std::swap(order[0], order[1]);  // controller, logger, mocap, setpoint, plant
  fly_in_order(order, 124, "controller-first");
}

TEST(StackStartup, PlantFirstControllerLast) {
  auto order = processes();
  std::reverse(order.begin(), order.end());  // plant, setpoint, mocap, controller, logger
  std::swap(order[3], order[4]);             // ... logger, controller
  fly_in_order(order, 125, "plant-first");
}
