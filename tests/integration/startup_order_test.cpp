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
  return {
      {"logger",
       "    exec: pf-logger\n    args: [\"--ready-topics\", "
       "\"pf/sim/truth,pf/vehicle/command,pf/mocap/pose,pf/setpoint\"]\n"},
      {"controller",
       "    exec: pf-controller\n    args: [\"--clock\", \"lockstep\", \"--profile\", \"lab\"]\n"},
      {"mocap", "    exec: pf-mocap\n    args: [\"--clock\", \"lockstep\", \"--profile\", \"lab\"]\n"},
      {"setpoint",
       "    exec: pf-setpoint\n    args: [\"--clock\", \"lockstep\", \"--mission\", \"square\"]\n"},
      {"plant",
       "    exec: pf-plant\n    required: true\n    args: [\"--clock\", \"lockstep\", \"--profile\", "
       "\"lab\", \"--duration\", \"6\", "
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

// A recorder that stops confirming its progress stalls the lockstep run at the recorder window
// instead of letting the plant run on and the DDS histories overwrite what it has not recorded.
TEST(StackRecorderWindow, PlantWaitsForTheRecorderAndNamesItWhenItFallsSilent) {
  const auto dir = fresh_dir("recorder-window");
  write_file(dir / "plant.yaml", "lockstep:\n  recorder_window_steps: 32\n  step_timeout_s: 2\n");
  std::string yaml = "name: recorder-window\nprocesses:\n";
  for (const auto& p : processes()) {
    if (std::string(p.name) == "logger" || std::string(p.name) == "plant") continue;
    yaml += "  - name: " + std::string(p.name) + "\n" + p.yaml;
  }
  // "silent-recorder" never acks: the plant may run 32 steps (+ the 16-step check period) ahead.
  yaml += "  - name: plant\n    exec: pf-plant\n    required: true\n    config: " +
          (dir / "plant.yaml").string() +
          "\n    args: [\"--clock\", \"lockstep\", \"--profile\", \"lab\", \"--duration\", \"6\", "
          "\"--end-ack-from\", \"silent-recorder\"]\n";
  write_file(dir / "launch.yaml", yaml);
  const auto r = launch((dir / "launch.yaml").string(), dir / "run", 132);
  EXPECT_NE(r.exit_code, 0);
  const std::string log = read_file(dir / "run" / "plant.log");
  // At step 48 the plant waits for "recorded through step 16" (48 - 32), which never comes.
  EXPECT_NE(log.find("no answer from silent-recorder for step 16"), std::string::npos) << log;
  const auto published = nlohmann::json::parse(read_file(dir / "run" / "published-pf-plant.json"));
  EXPECT_EQ(published["topics"]["pf/sim/truth"], 48) << "steps 0..47, then the wait at step 48";
}

// A mocap that dies inside its promise of frames leaves no ack for the plant to miss: the
// controller waits for the promised pose, and the plant's timeout says so, naming the mocap.
// At 500 Hz with a 100 Hz mocap, t = 5.01 s is step 2505, a frame between two renewals (every
// 100th frame: steps 500, 1000, ..., 2500, 3000).
TEST(StackLockstep, AMocapGoneInsideItsPromiseIsNamedByThePlantsTimeout) {
  const auto dir = fresh_dir("promise-broken");
  write_file(dir / "plant.yaml", "lockstep:\n  step_timeout_s: 2\n");
  std::string yaml = "name: promise-broken\nprocesses:\n";
  for (const auto& p : processes()) {
    const std::string name = p.name;
    if (name == "logger" || name == "plant") continue;
    if (name == "mocap") {
      yaml +=
          "  - name: mocap\n    exec: pf-mocap\n    args: [\"--clock\", \"lockstep\", \"--profile\", "
          "\"lab\", "
          "\"--fault\", \"exit@5.01\"]\n";
      continue;
    }
    yaml += "  - name: " + name + "\n" + p.yaml;
  }
  yaml += "  - name: plant\n    exec: pf-plant\n    required: true\n    config: " +
          (dir / "plant.yaml").string() +
          "\n    args: [\"--clock\", \"lockstep\", \"--profile\", \"lab\", \"--duration\", \"8\"]\n";
  write_file(dir / "launch.yaml", yaml);
  const auto r = launch((dir / "launch.yaml").string(), dir / "run", 146);
  EXPECT_NE(r.exit_code, 0);
  const std::string log = read_file(dir / "run" / "plant.log");
  EXPECT_NE(
      log.find("no answer from the controller (which waits for the sample mocap promised for this step) "
               "for step 2505"),
      std::string::npos)
      << log;
  EXPECT_NE(read_file(dir / "run" / "mocap.log").find("fault injected: exiting at the truth of t = 5.010 s"),
            std::string::npos);
}
