// The distributed stack in lockstep computes what the in-process simulation computes, bit for bit
// (up to 1e-9), and two runs with the same seed write identical command logs.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "stack_harness.hpp"

using namespace pf::test;

namespace {

nlohmann::json distributed(const std::string& profile, int domain, const std::vector<std::string>& vars,
                           std::filesystem::path* run_dir_out = nullptr) {
  const auto dir = fresh_dir("lockstep-" + profile + "-" + std::to_string(domain));
  const auto run_dir = dir / "run";
  const auto launched = launch(source("services/launch/square_" + profile + ".yaml"), run_dir, domain, vars);
  EXPECT_EQ(launched.exit_code, 0) << read_file(dir / "run.launch.err");
  std::string report_args = " --json";
  for (const auto& v : vars) {
    if (v.rfind("noise=", 0) == 0) report_args += " --noise " + v.substr(6);
  }
  const auto report =
      run(quote(bin("pf-flight-report")) + " " + quote((run_dir / "logger").string()) + report_args,
          (dir / "report.err").string());
  EXPECT_EQ(report.exit_code, 0) << read_file(dir / "report.err") << "\nplant log:\n"
                                 << read_file(run_dir / "plant.log");
  if (run_dir_out) *run_dir_out = run_dir;
  return last_json_line(report.out);
}

nlohmann::json in_process(const std::string& args) {
  const auto r = run(quote(bin("pf-reproduce")) + " " + args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  return last_json_line(r.out);
}

void expect_same_flight(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_FALSE(a.at("diverged").get<bool>()) << a.dump();
  ASSERT_FALSE(b.at("diverged").get<bool>()) << b.dump();
  for (const char* key : {"iae_true", "iae_meas"}) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(a.at(key)[i].get<double>(), b.at(key)[i].get<double>(), 1e-9) << key << "[" << i << "]";
    }
  }
  EXPECT_NEAR(a.at("final_position_error_m").get<double>(), b.at("final_position_error_m").get<double>(),
              1e-9);
  EXPECT_NEAR(a.at("max_thrust_n").get<double>(), b.at("max_thrust_n").get<double>(), 1e-9);
  EXPECT_NEAR(a.at("max_torque_nm").get<double>(), b.at("max_torque_nm").get<double>(),
              1e-9 * b.at("max_torque_nm").get<double>());
}

}  // namespace

// "lockstep run finished: N steps, ..., S sensing rounds; ..." from the plant's log.
std::pair<long, long> steps_and_sensing_rounds(const std::filesystem::path& run_dir) {
  const std::string log = read_file(run_dir / "plant.log");
  const auto at = log.find("lockstep run finished: ");
  if (at == std::string::npos) return {-1, -1};
  const long steps = std::stol(log.substr(at + 23));
  const auto rounds_end = log.find(" sensing rounds", at);
  if (rounds_end == std::string::npos) return {steps, -1};
  const auto rounds_start = log.rfind(' ', rounds_end - 1) + 1;
  return {steps, std::stol(log.substr(rounds_start, rounds_end - rounds_start))};
}

TEST(StackLockstep, LabSquareEqualsInProcessSimulation) {
  std::filesystem::path run_dir;
  const auto a = distributed("lab", 120, {"noise=none"}, &run_dir);
  const auto b = in_process("--profile lab --noise none");
  expect_same_flight(a, b);
  EXPECT_LT(a.at("final_position_error_m").get<double>(), 0.05);
  // Lookahead: only the 2 500 mocap frames (the mission's way-points and re-sends fall on them)
  // need a sensing round; the other four steps in five are IMU out, command back.
  EXPECT_EQ(steps_and_sensing_rounds(run_dir), std::make_pair(12500L, 2500L))
      << read_file(run_dir / "plant.log");
  // The mocap promises 100 frames per ack (services/mocap/mocap.yaml): its first ack, asked, and
  // one at every 100th frame after, instead of one per frame. The flight above is the same.
  // Steps, not rows: a clock the plant re-sent is answered again.
  std::istringstream acks(read_file(run_dir / "logger" / "pf_lockstep_ack.csv"));
  std::set<std::string> mocap_ack_steps;
  for (std::string line; std::getline(acks, line);) {
    if (line.rfind("1,mocap,", 0) == 0) mocap_ack_steps.insert(line.substr(8, line.find(',', 8) - 8));
  }
  EXPECT_EQ(mocap_ack_steps.size(), 1u + 2499 / 100);
  EXPECT_EQ(mocap_ack_steps.count("0"), 1u);
  EXPECT_EQ(mocap_ack_steps.count("500"), 1u) << "the 100th frame after step 0's";
}

TEST(StackLockstep, LabSquareWithoutLookaheadIsTheSameFlight) {
  std::filesystem::path run_dir;
  const auto a = distributed("lab", 133, {"noise=none", "lookahead=off"}, &run_dir);
  expect_same_flight(a, in_process("--profile lab --noise none"));
  EXPECT_EQ(steps_and_sensing_rounds(run_dir), std::make_pair(12500L, 12500L))
      << read_file(run_dir / "plant.log");
}

TEST(StackLockstep, PaperSquareAt4kHzEqualsInProcessSimulation) {
  const auto a = distributed("paper", 121, {"noise=none"});
  const auto b = in_process("--profile paper --attitude-rate 4000 --position-rate 4000 --noise none");
  expect_same_flight(a, b);
  EXPECT_LT(a.at("final_position_error_m").get<double>(), 0.05);
}

TEST(StackLockstep, SameSeedGivesByteIdenticalCommandLogsAndMatchesInProcessNoise) {
  const std::vector<std::string> vars = {"noise=paper", "seed=7", "duration=6"};
  std::filesystem::path first, second;
  const auto a = distributed("lab", 122, vars, &first);
  const auto b = distributed("lab", 123, vars, &second);
  const std::string commands_a = read_file(first / "logger" / "pf_vehicle_command.csv");
  const std::string commands_b = read_file(second / "logger" / "pf_vehicle_command.csv");
  const auto rows = std::count(commands_a.begin(), commands_a.end(), '\n');
  EXPECT_EQ(rows, 1 + 3000) << "header + one command per step at 500 Hz for 6 s";
  EXPECT_TRUE(commands_a == commands_b) << "command logs differ between two runs with the same seed";
  // The noise streams are the in-process simulation's too: same seed, same flight.
  expect_same_flight(a, in_process("--profile lab --noise paper --seed 7 --duration 6"));
}

// A second mocap system is one more ack name in the plant's sensor list, with no change to the
// protocol's types: its 120 Hz frames, at the 500 Hz plant's first step at or after each frame
// time, get sensing rounds of their own where they miss the 100 Hz grid, the
// controller takes both systems' poses (in an order of their content, not of their arrival), the
// recorder waits for both, and the run is as deterministic as with one.
TEST(StackLockstep, TwoMocapSourcesNeedNoProtocolChangeAndStayDeterministic) {
  const auto fly = [](int domain) {
    const auto dir = fresh_dir("lockstep-two-mocaps-" + std::to_string(domain));
    const auto launched =
        launch(source("tests/integration/square_lab_two_mocaps.yaml"), dir / "run", domain, {"duration=6"});
    EXPECT_EQ(launched.exit_code, 0) << read_file(dir / "run.launch.err")
                                     << read_file(dir / "run" / "plant.log");
    return dir / "run";
  };
  const auto first = fly(134), second = fly(135);
  // Frames at every 10 ms (600 in 6 s) and at the steps after every 8.33 ms (720), 240 of them at
  // the same steps.
  EXPECT_EQ(steps_and_sensing_rounds(first), std::make_pair(3000L, 1080L)) << read_file(first / "plant.log");
  const std::string commands = read_file(first / "logger" / "pf_vehicle_command.csv");
  EXPECT_EQ(std::count(commands.begin(), commands.end(), '\n'), 1 + 3000);
  EXPECT_TRUE(commands == read_file(second / "logger" / "pf_vehicle_command.csv"))
      << "command logs differ between two runs with the same seeds";
  // Every frame of both systems is recorded (the END counts 1320; a final pose at the END's own
  // step may follow it from each), and the END clock lists both with their topic.
  const std::string poses = read_file(first / "logger" / "pf_mocap_pose.csv");
  const auto pose_rows = std::count(poses.begin(), poses.end(), '\n') - 1;
  EXPECT_GE(pose_rows, 1320);
  EXPECT_LE(pose_rows, 1322);
  const std::string clock = read_file(first / "logger" / "pf_lockstep_clock.csv");
  const auto last_row = clock.substr(clock.rfind('\n', clock.size() - 2) + 1);
  EXPECT_NE(last_row.find(",mocap;mocap2;setpoint,pf/mocap/pose;pf/mocap/pose;pf/setpoint,"),
            std::string::npos)
      << last_row;
  const auto summary = nlohmann::json::parse(read_file(first / "logger" / "summary.json"));
  for (const auto& [topic, t] : summary.at("topics").items())
    EXPECT_EQ(t.at("gaps").get<uint64_t>(), 0u) << topic;
  EXPECT_EQ(summary.at("topics").at("pf/mocap/pose").at("count").get<long>(), pose_rows);
}
