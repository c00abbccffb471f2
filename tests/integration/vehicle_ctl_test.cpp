// pf-vehicle-ctl against real realtime stacks: KILL mid-flight, the latch, DISARM + ARM, and the
// vehicle's refusals. The test waits for states (the truth it hears over DDS, the tool's exit)
// with generous guards, and asserts on what the logger recorded, never on timings.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "dds/app.hpp"
#include "stack_harness.hpp"
#include "tools/flight_report/csv_table.hpp"

using namespace pf::test;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kKillDomain = 171;
constexpr int kNoPoseDomain = 172;
constexpr int kNoControllerDomain = 173;
constexpr const char* kSender = "vehicle-ctl-test";
// Guards only: a loaded 2-core machine starts five DDS processes slowly, but never this slowly.
constexpr auto kGuard = std::chrono::seconds(120);

// A pf-launch this test started itself, so that it stops exactly that one, by PID; pf-launch in
// turn stops what it started.
class Launch {
 public:
  Launch(const fs::path& launch_file, const fs::path& run_dir, int domain)
      : out_(run_dir.string() + ".launch.out") {
    std::vector<std::string> args = {bin("pf-launch"), launch_file.string(),  "--root",
                                     source_root(),    "--run-dir",           run_dir.string(),
                                     "--domain",       std::to_string(domain)};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = 0;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Launch() { stop(); }
  Launch(const Launch&) = delete;
  Launch& operator=(const Launch&) = delete;

  bool started() const { return pid_ > 0; }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
    exit_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = 0;
    return false;
  }
  // SIGINT (pf-launch then stops its processes in reverse order) and wait; the exit status.
  int stop() {
    if (!running()) return exit_;
    ::kill(pid_, SIGINT);
    const auto give_up = Clock::now() + kGuard;
    while (running()) {
      if (Clock::now() > give_up) {
        ::kill(pid_, SIGKILL);
        int status = 0;
        ::waitpid(pid_, &status, 0);
        pid_ = 0;
        exit_ = 137;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return exit_;
  }
  std::string output() const { return read_file(out_); }

 private:
  std::string out_;
  pid_t pid_ = 0;
  int exit_ = -1;
};

// The latest pf/sim/truth sample, heard over DDS.
class TruthWatch {
 public:
  explicit TruthWatch(int domain) : participant_(domain, "vehicle-ctl-test") {
    participant_.make_reader<pf::msg::SimTruthPubSubType>(
        pf::dds::kSimTruth,
        [this](const pf::msg::SimTruth& t) {
          std::lock_guard lock(mutex_);
          latest_ = t;
        },
        pf::dds::QosSet::Realtime);
  }
  ~TruthWatch() { participant_.close(); }

  // Polls until `ok` holds for `hold` without a break; false after `guard`.
  bool wait_for(const std::function<bool(const pf::msg::SimTruth&)>& ok, std::chrono::milliseconds hold,
                std::chrono::seconds guard = kGuard) {
    const auto give_up = Clock::now() + guard;
    auto since = Clock::time_point::max();  // max: the condition does not hold now
    while (Clock::now() < give_up) {
      const auto t = latest();
      if (t && ok(*t)) {
        since = std::min(since, Clock::now());
        if (Clock::now() - since >= hold) return true;
      } else {
        since = Clock::time_point::max();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  std::optional<pf::msg::SimTruth> latest() {
    std::lock_guard lock(mutex_);
    return latest_;
  }
  std::string where() {
    const auto t = latest();
    if (!t) return "no truth heard";
    return "truth at t = " + std::to_string(t->stamp_ns() * 1e-9) +
           " s: z = " + std::to_string(t->position()[2]) + " m, vz = " + std::to_string(t->velocity()[2]) +
           " m/s, thrust " + std::to_string(t->thrust()) + " N";
  }

 private:
  std::mutex mutex_;
  std::optional<pf::msg::SimTruth> latest_;
  pf::dds::Participant participant_;  // last: closed first, before what its callback touches
};

CommandResult vehicle_ctl(const std::string& args, int domain, const fs::path& err) {
  return run(quote(bin("pf-vehicle-ctl")) + " " + args + " --sender " + kSender + " --domain " +
                 std::to_string(domain),
             err.string());
}

// The run directory's logs, for failure messages.
std::string logs(const fs::path& run_dir) {
  std::string out;
  for (const char* name : {"launch.log", "arm.log", "controller.log", "plant.log"}) {
    if (fs::exists(run_dir / name)) out += std::string("--- ") + name + "\n" + read_file(run_dir / name);
  }
  return out;
}

// A realtime stack in `dir` with some of the five processes, the plant running until the launch
// is stopped (the test stops it once it has what it needs).
fs::path write_stack(const fs::path& dir, const std::vector<std::string>& processes, bool arm) {
  const std::map<std::string, std::string> entries = {
      {"logger", "exec: pf-logger\n    args: [--clock, realtime]"},
      {"controller", "exec: pf-controller\n    args: [--clock, realtime, --profile, lab]"},
      {"mocap", "exec: pf-mocap\n    args: [--clock, realtime, --profile, lab]"},
      {"setpoint", "exec: pf-setpoint\n    args: [--clock, realtime, --mission, hover]"},
      {"plant",
       "exec: pf-plant\n    required: true\n    args: [--clock, realtime, --profile, lab, --duration, '0']"},
  };
  std::string text = "name: vehicle-ctl\n";
  if (arm) text += "arm: {when: ready, timeout_s: 60}\n";
  text += "processes:\n";
  for (const auto& p : processes) text += "  - name: " + p + "\n    " + entries.at(p) + "\n";
  write_file(dir / "launch.yaml", text);
  return dir / "launch.yaml";
}

// Polls `pf-vehicle-ctl status --json` until `ok` holds for the vehicle part; false after the guard.
bool wait_status(int domain, const fs::path& err, const std::function<bool(const nlohmann::json&)>& ok,
                 nlohmann::json* last) {
  const auto give_up = Clock::now() + kGuard;
  while (Clock::now() < give_up) {
    const auto r = vehicle_ctl("status --json --timeout 5", domain, err);
    if (r.exit_code == 0) {
      *last = last_json_line(r.out);
      if (ok((*last)["vehicle"])) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

// Waits until `ok` holds for `hold`. A scheduling stall of a loaded machine can trip the
// controller's IMU watchdog (failsafe: thrust 0, it lands) or the vehicle's command timeout
// (disarmed); neither is what these tests are about, so the vehicle is then armed again, as an
// operator would, and the test says so in its output. Never while killed: that latch is tested.
bool fly_until(TruthWatch& truth, const std::function<bool(const pf::msg::SimTruth&)>& ok,
               std::chrono::milliseconds hold, int domain, const fs::path& dir, int* rearms) {
  const auto give_up = Clock::now() + kGuard;
  while (Clock::now() < give_up) {
    if (truth.wait_for(ok, hold, std::chrono::seconds(5))) return true;
    const auto r = vehicle_ctl("status --json", domain, dir / "recover-status.err");
    if (r.exit_code != 0) continue;
    const auto s = last_json_line(r.out);
    const std::string arming = s["vehicle"]["arming"];
    if (arming == "killed") return false;
    const bool failsafe = !s["controller"].is_null() && s["controller"]["mode"] == "FAILSAFE";
    if (arming == "armed" && !failsafe) continue;  // still on its way
    ++*rearms;
    std::cout << "vehicle-ctl-test: the flight was interrupted (" << s.dump() << "); arming again\n";
    vehicle_ctl("arm --wait-ready 30", domain, dir / "recover-arm.err");
  }
  return false;
}

}  // namespace

TEST(StackVehicleCtl, KillMidFlightCutsThrustAtTheNextStep) {
  const auto dir = fresh_dir("vehicle-ctl-kill");
  const auto run_dir = dir / "run";
  const auto file = write_stack(dir, {"logger", "controller", "mocap", "setpoint", "plant"}, true);
  TruthWatch truth(kKillDomain);
  Launch launch(file, run_dir, kKillDomain);
  ASSERT_TRUE(launch.started());

  // Armed by the launch file's `arm:`, it takes off from the ground to the mission's 1 m.
  auto hovering = [](const pf::msg::SimTruth& t) {
    return std::abs(t.position()[2] - 1.0) < 0.1 && std::abs(t.velocity()[2]) < 0.1;
  };
  const auto arm_deadline = Clock::now() + kGuard;
  while (read_file(run_dir / "launch.log").find("arm: ") == std::string::npos &&
         Clock::now() < arm_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_NE(read_file(run_dir / "launch.log").find("arm: vehicle armed"), std::string::npos) << logs(run_dir);
  int rearms = 0;
  ASSERT_TRUE(fly_until(truth, hovering, std::chrono::milliseconds(1000), kKillDomain, dir, &rearms))
      << truth.where() << "\n"
      << launch.output() << logs(run_dir);

  const auto killed = vehicle_ctl("kill", kKillDomain, dir / "kill.err");
  ASSERT_EQ(killed.exit_code, 0) << killed.out << read_file(dir / "kill.err") << logs(run_dir);
  EXPECT_EQ(killed.out, "killed\n");

  // It falls and stays down: the KILL is latched.
  ASSERT_TRUE(
      truth.wait_for([](const auto& t) { return t.position()[2] == 0.0; }, std::chrono::milliseconds(500)))
      << truth.where() << logs(run_dir);
  const auto refused = vehicle_ctl("arm", kKillDomain, dir / "arm-killed.err");
  EXPECT_EQ(refused.exit_code, 1) << refused.out << read_file(dir / "arm-killed.err");
  EXPECT_NE(refused.out.find("DISARM"), std::string::npos) << refused.out;
  EXPECT_NE(refused.out.find("refused"), std::string::npos) << refused.out;

  const auto disarmed = vehicle_ctl("disarm", kKillDomain, dir / "disarm.err");
  ASSERT_EQ(disarmed.exit_code, 0) << disarmed.out << read_file(dir / "disarm.err");
  EXPECT_EQ(disarmed.out, "disarmed\n");
  const auto armed = vehicle_ctl("arm --wait-ready 60", kKillDomain, dir / "arm.err");
  ASSERT_EQ(armed.exit_code, 0) << armed.out << read_file(dir / "arm.err") << logs(run_dir);
  EXPECT_NE(armed.out.find("armed\n"), std::string::npos) << armed.out;
  ASSERT_TRUE(fly_until(
      truth, [](const auto& t) { return t.position()[2] > 0.5; }, std::chrono::milliseconds(200), kKillDomain,
      dir, &rearms))
      << truth.where() << logs(run_dir);
  RecordProperty("rearms_after_stalls", rearms);

  EXPECT_EQ(launch.stop(), 0) << launch.output();

  // The recording: the first KILLED status, and the first ARMED one after it.
  const auto status = pf::report::CsvTable::load((run_dir / "logger" / "pf_vehicle_status.csv").string());
  const auto s_stamp = status.column("stamp_ns"), s_arming = status.column("arming");
  std::optional<uint64_t> killed_ns, rearmed_ns;
  for (std::size_t i = 0; i < status.rows(); ++i) {
    const uint64_t arming = status.integer(i, s_arming), stamp = status.integer(i, s_stamp);
    if (!killed_ns && arming == pf::msg::ARMING_KILLED) killed_ns = stamp;
    if (killed_ns && !rearmed_ns && arming == pf::msg::ARMING_ARMED) rearmed_ns = stamp;
  }
  ASSERT_TRUE(killed_ns) << "no KILLED status recorded";
  ASSERT_TRUE(rearmed_ns) << "no ARMED status recorded after the kill";

  const auto t = pf::report::CsvTable::load((run_dir / "logger" / "pf_sim_truth.csv").string());
  const auto t_stamp = t.column("stamp_ns"), t_step = t.column("step"), t_thrust = t.column("thrust"),
             t_z = t.column("position_z");
  ASSERT_GE(t.rows(), 2u);
  // One plant period, from the recording itself (2 ms at the lab profile's 500 Hz).
  const uint64_t period_ns =
      (t.integer(1, t_stamp) - t.integer(0, t_stamp)) / (t.integer(1, t_step) - t.integer(0, t_step));
  EXPECT_EQ(period_ns, 2'000'000u);

  std::size_t after_kill = 0, thrusting = 0;
  std::optional<double> z_at_kill, z_before_rearm;
  double z_after_rearm = 0.0;
  std::string first_thrusting;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const uint64_t stamp = t.integer(i, t_stamp);
    const double z = t.number(i, t_z);
    // The controller idles on the same KILL and may zero the thrust a little before the vehicle
    // cuts, so "flying" is judged at the last thrust before the KILLED status.
    if (stamp <= *killed_ns && t.number(i, t_thrust) != 0.0) z_at_kill = z;
    if (stamp >= *killed_ns + period_ns && stamp < *rearmed_ns) {
      ++after_kill;
      if (t.number(i, t_thrust) != 0.0 && thrusting++ == 0) {
        first_thrusting = std::to_string(stamp) + " ns: " + std::to_string(t.number(i, t_thrust)) + " N";
      }
    }
    if (stamp < *rearmed_ns) z_before_rearm = z;
    if (stamp > *rearmed_ns) z_after_rearm = std::max(z_after_rearm, z);
  }
  ASSERT_TRUE(z_at_kill);
  EXPECT_GT(*z_at_kill, 0.5) << "the vehicle was not flying when the KILL was sent";
  EXPECT_GT(after_kill, 0u) << "no truth recorded between the kill and the new ARM";
  EXPECT_EQ(thrusting, 0u) << "truth samples with thrust after the first KILLED status (" << *killed_ns
                           << " ns) + one period; first at " << first_thrusting;
  ASSERT_TRUE(z_before_rearm);
  EXPECT_EQ(*z_before_rearm, 0.0) << "the killed vehicle is not on the ground";
  EXPECT_GT(z_after_rearm, 0.5) << "no take-off after DISARM + ARM";
}

TEST(StackVehicleCtl, ArmRefusedWithStaleInputsSaysWhy) {
  {
    // No pf-mocap: no pose, so the controller's commands say its inputs are not fresh.
    const auto dir = fresh_dir("vehicle-ctl-no-pose");
    const auto run_dir = dir / "run";
    Launch launch(write_stack(dir, {"controller", "setpoint", "plant"}, false), run_dir, kNoPoseDomain);
    ASSERT_TRUE(launch.started());
    nlohmann::json last;
    ASSERT_TRUE(wait_status(
        kNoPoseDomain, dir / "status.err",
        [](const auto& v) { return v["command_fresh"].template get<bool>(); }, &last))
        << "the controller's commands never reached the vehicle: " << last.dump() << logs(run_dir);
    EXPECT_FALSE(last["vehicle"]["armable"].get<bool>()) << last.dump();

    const auto r = vehicle_ctl("arm", kNoPoseDomain, dir / "arm.err");
    EXPECT_EQ(r.exit_code, 1) << r.out << read_file(dir / "arm.err");
    EXPECT_NE(r.out.find("controller not ready"), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;

    const auto json = vehicle_ctl("arm --json", kNoPoseDomain, dir / "arm-json.err");
    EXPECT_EQ(json.exit_code, 1) << json.out;
    const auto answer = last_json_line(json.out);
    EXPECT_EQ(answer["result"], "refused") << json.out;
    EXPECT_EQ(answer["status"]["arming"], "disarmed") << json.out;
    EXPECT_EQ(answer["status"]["last_control_sender"], kSender) << json.out;
    EXPECT_EQ(launch.stop(), 0) << launch.output();
  }
  {
    // No pf-controller at all: the vehicle has never seen a command.
    const auto dir = fresh_dir("vehicle-ctl-no-controller");
    const auto run_dir = dir / "run";
    Launch launch(write_stack(dir, {"setpoint", "plant"}, false), run_dir, kNoControllerDomain);
    ASSERT_TRUE(launch.started());
    // The first status may take a while on a loaded machine: --timeout covers hearing it too.
    const auto r = vehicle_ctl("arm --timeout 60", kNoControllerDomain, dir / "arm.err");
    EXPECT_EQ(r.exit_code, 1) << r.out << read_file(dir / "arm.err") << logs(run_dir);
    EXPECT_TRUE(r.out.find("no command") != std::string::npos || r.out.find("stale") != std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("refused"), std::string::npos) << r.out;
    EXPECT_EQ(launch.stop(), 0) << launch.output();
  }
}
