#pragma once
// The realtime stack without pf-plant: pf-px4-bridge is the vehicle and pf-px4-emulator (an
// independent PX4 over DDS) the drone, started by the test, signalled by PID. Shared by the PX4
// flight tests and the square comparison.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "realtime_stack.hpp"
#include "test_files.hpp"
#include "tools/flight_report/csv_table.hpp"

namespace pf::test::px4 {

using namespace rt;
using nlohmann::json;
using pf::report::CsvTable;

inline constexpr double kDurationS = 120.0;
inline constexpr const char* kControllerConfig = "failsafe: {pose_timeout_s: 0.3, imu_timeout_s: 0.3}\n";
// The bridge in the flights: the shipped airframe, and a command timeout wide enough for a loaded
// 2-core machine (as the controller's limits above), so only the faults a test injects trip it.
inline constexpr double kTestCommandTimeoutS = 0.2;
inline constexpr const char* kBridgeConfig =
    "airframe: {arm_length_m: 0.18, max_thrust_per_rotor_n: 2.5, yaw_moment_ratio_m: 0.016}\n"
    "safety: {command_timeout_s: 0.2, disarm_after_stale_s: 1.0}\n";

inline json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return json();
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return json();  // caught between the emulator's write and rename: the next read has it
  }
}

// The stack without pf-plant: pf-px4-bridge is the vehicle, pf-px4-emulator the drone.
class Px4Flight {
 public:
  struct Options {
    std::string mission = "hover";
    std::vector<std::string> emulator_args;
    std::string bridge_yaml;    // pf-px4-bridge --config text; empty: kBridgeConfig
    std::string emulator_yaml;  // pf-px4-emulator --config text; empty: its defaults
    bool with_mocap = true;
    bool with_emulator = true;
  };
  Px4Flight(const std::string& name, int domain, Options o)
      : dir_(fresh_dir("px4-" + name)), observer_(domain), domain_(domain), options_(std::move(o)) {
    write_file(dir_ / "controller.yaml", kControllerConfig);
    StackOptions s;
    s.dir = dir_;
    s.bin_dir = std::filesystem::path(bin(""));
    s.domain = domain;
    s.mission = options_.mission;
    s.controller_config = (dir_ / "controller.yaml").string();
    s.services = {Service::Controller, Service::Setpoint, Service::Logger};
    if (options_.with_mocap) s.services.push_back(Service::Mocap);
    stack_ = std::make_unique<RealtimeStack>(s);
    write_file(dir_ / "bridge.yaml",
               options_.bridge_yaml.empty() ? std::string(kBridgeConfig) : options_.bridge_yaml);
  }
  ~Px4Flight() {
    if (stack_) stack_->stop_all(Seconds(10.0));
  }

  void start() {
    if (options_.with_emulator) {
      std::vector<std::string> args = {
          bin("pf-px4-emulator"), "--domain",   std::to_string(domain_),   "--report",
          report_path(),          "--duration", std::to_string(kDurationS)};
      if (!options_.emulator_yaml.empty()) {
        write_file(dir_ / "emulator.yaml", options_.emulator_yaml);
        args.insert(args.end(), {"--config", (dir_ / "emulator.yaml").string()});
      }
      args.insert(args.end(), options_.emulator_args.begin(), options_.emulator_args.end());
      ASSERT_TRUE(emulator_.spawn(args, dir_ / "emulator.log"));
    }
    ASSERT_TRUE(bridge_.spawn({bin("pf-px4-bridge"), "--config", (dir_ / "bridge.yaml").string(), "--domain",
                               std::to_string(domain_)},
                              dir_ / "bridge.log"));
    std::string error;
    ASSERT_TRUE(stack_->start_all(&error)) << error;
  }
  void start_and_arm() {
    ASSERT_NO_FATAL_FAILURE(start());
    std::string out;
    ASSERT_EQ(stack_->arm(60.0, &out), 0) << out << "\nbridge log:\n" << bridge_log();
  }
  // `killed`: services the test itself killed, whose end is not judged.
  void stop(const std::set<Service>& killed = {}) {
    const auto stopped = stack_->stop_all(Seconds(20.0));
    for (const auto& [service, st] : stopped)
      if (!killed.count(service)) {
        EXPECT_TRUE(exited_zero(st)) << name(service) << ": " << describe_status(st);
      }
    for (Process* p : {&bridge_, &emulator_}) {
      if (p->pid() <= 0) continue;
      p->signal(SIGCONT);  // a test may have stopped it
      p->signal(SIGTERM);
      const auto st = p->wait(Seconds(10.0));
      ASSERT_TRUE(st);
      EXPECT_TRUE(exited_zero(st)) << p->log() << ": " << describe_status(*st);
    }
  }

  std::string report_path() const { return (dir_ / "emulator.json").string(); }
  json report() const { return read_json(report_path()); }
  // Waits until the emulator's report satisfies `done`.
  bool wait_report(const std::function<bool(const json&)>& done, Seconds timeout) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
    while (Clock::now() < end) {
      const json r = report();
      if (!r.is_null() && done(r)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  bool wait_log(Process& p, const std::string& text, Seconds timeout) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
    while (Clock::now() < end) {
      if (read_file(p.log()).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  std::string bridge_log() const { return read_file(dir_ / "bridge.log"); }
  CsvTable table(const std::string& file) const {
    return CsvTable::load((dir_ / "logger-1" / file).string());
  }
  Observer& observer() { return observer_; }
  RealtimeStack& stack() { return *stack_; }
  Process& bridge() { return bridge_; }
  Process& emulator() { return emulator_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  Observer observer_;
  int domain_;
  Options options_;
  std::unique_ptr<RealtimeStack> stack_;
  Process emulator_, bridge_;
};

inline bool hovering(const Snapshot& s) { return s.truth && s.truth->position()[2] > 0.9; }

}  // namespace pf::test::px4
