// The launch file's `arm:` key: how it is read and refused, the process it adds, and how the
// supervisor reports that process's end (without ever stopping the launch for it).
#include <gtest/gtest.h>
#include <signal.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "launch_error.hpp"
#include "launch_file_parser.hpp"
#include "launcher_harness.hpp"
#include "supervisor.hpp"

namespace pf::launch::test {
namespace {

namespace fs = std::filesystem;

// Domain of the one test that runs the real pf-vehicle-ctl (no vehicle on it, ever).
constexpr int kNoVehicleDomain = 174;

const std::string kMarkerProcess =
    "  - name: marker\n    exec: /bin/sh\n    args: ['-c', 'touch \"$PF_RUN_DIR/started\"']\n";

std::string vehicle_ctl_path() {
  return (fs::canonical(fs::path(PF_LAUNCH_BINARY)).parent_path() / "pf-vehicle-ctl").string();
}

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// ---- parsing ----

TEST(LaunchArmKey, IsReadWithItsDefault) {
  const LaunchSpec with =
      parse_launch_text("processes:\n  - {name: a, exec: /bin/true}\narm: {when: ready}\n", "f.yaml", "/tmp");
  ASSERT_TRUE(with.arm);
  EXPECT_EQ(with.arm->when, "ready");
  EXPECT_EQ(with.arm->timeout_s, 30.0);
  EXPECT_EQ(with.arm->line, 3);
  const LaunchSpec timed =
      parse_launch_text("arm:\n  when: ready\n  timeout_s: 2.5\nprocesses:\n  - {name: a, exec: /bin/true}\n",
                        "f.yaml", "/tmp");
  ASSERT_TRUE(timed.arm);
  EXPECT_EQ(timed.arm->timeout_s, 2.5);
  EXPECT_FALSE(parse_launch_text("processes:\n  - {name: a, exec: /bin/true}\n", "f.yaml", "/tmp").arm);
}

struct BadArmCase {
  std::string label;
  std::string yaml;
  std::string expected;  // in the one-line error, after the file name
};

void PrintTo(const BadArmCase& c, std::ostream* os) { *os << c.label; }

std::vector<BadArmCase> bad_arm_cases() {
  return {
      {"UnknownKey", "arm: {when: ready, wait: 3}\nprocesses:\n" + kMarkerProcess,
       "bad.yaml:1: arm.wait: unknown key 'wait' (known keys: when, timeout_s, host)"},
      {"WhenNotReady", "arm:\n  when: takeoff\nprocesses:\n" + kMarkerProcess,
       "bad.yaml:2: arm.when: 'takeoff' is not supported (the only value is 'ready'"},
      {"WhenNotAString", "arm:\n  when: [ready]\nprocesses:\n" + kMarkerProcess,
       "bad.yaml:2: arm.when: expected a string, got a list"},
      {"MissingWhen", "processes:\n" + kMarkerProcess + "arm: {timeout_s: 3}\n",
       "arm.when: missing required key"},
      {"ZeroTimeout", "arm: {when: ready, timeout_s: 0}\nprocesses:\n" + kMarkerProcess,
       "bad.yaml:1: arm.timeout_s: must be > 0 and <= 3600 seconds, got 0"},
      {"TimeoutNotANumber", "arm: {when: ready, timeout_s: soon}\nprocesses:\n" + kMarkerProcess,
       "arm.timeout_s: expected a number of seconds, got 'soon'"},
      {"NotAMapping", "arm: true\nprocesses:\n" + kMarkerProcess,
       "bad.yaml:1: arm: expected a mapping, got 'true'"},
      {"RepeatedKey", "arm:\n  when: ready\n  when: ready\nprocesses:\n" + kMarkerProcess,
       "bad.yaml:3: arm.when: key appears more than once"},
      {"NameTaken",
       "processes:\n" + kMarkerProcess + "  - name: arm\n    exec: /bin/true\narm: {when: ready}\n",
       "bad.yaml:7: arm: adds a process named 'arm', but processes[1] already has that name"},
  };
}

class BadArmKeyTest : public ::testing::TestWithParam<BadArmCase> {};

TEST_P(BadArmKeyTest, IsRefusedWithFileLineAndKeyPathBeforeStartingAnything) {
  const TempDir dir;
  const fs::path file = dir.path() / "bad.yaml";
  const fs::path run_dir = dir.path() / "run";
  write_file(file, GetParam().yaml);
  const LauncherRun run = run_launcher({file.string(), "--run-dir", run_dir.string()}, dir.path());
  EXPECT_EQ(run.exit_status, 2) << run.out << run.err;
  EXPECT_NE(run.err.find(file.string() + ":"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(GetParam().expected), std::string::npos)
      << "missing '" << GetParam().expected << "' in: " << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one-line error expected: " << run.err;
  EXPECT_FALSE(fs::exists(run_dir)) << "nothing may start for a refused file";
}

INSTANTIATE_TEST_SUITE_P(Launcher, BadArmKeyTest, ::testing::ValuesIn(bad_arm_cases()),
                         [](const ::testing::TestParamInfo<BadArmCase>& info) { return info.param.label; });

// ---- the process it adds ----

class ArmDryRunTest : public ::testing::Test {
 protected:
  LauncherRun dry_run(const std::string& yaml, std::vector<std::string> extra = {}) const {
    write_file(dir_.path() / "launch.yaml", yaml);
    std::vector<std::string> args{(dir_.path() / "launch.yaml").string(), "--dry-run", "--run-dir",
                                  run_dir().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_launcher(args, dir_.path());
  }
  fs::path run_dir() const { return dir_.path() / "run"; }
  TempDir dir_;
};

TEST_F(ArmDryRunTest, ArmRunsLastWithTheLaunchsDomainAndVehicle) {
  const LauncherRun run = dry_run(
      "domain: 4\nvehicle: 3\narm: {when: ready, timeout_s: 12.5}\n"
      "processes:\n  - {name: plant, exec: /bin/echo}\n  - {name: tool, exec: /bin/echo, pass_common: "
      "false}\n");
  ASSERT_EQ(run.exit_status, 0) << run.err;
  const std::string expected = "arm: PF_RUN_DIR=" + run_dir().string() + " " + vehicle_ctl_path() +
                               " arm --wait-ready 12.5 --sender pf-launch --domain 4 --vehicle 3\n";
  ASSERT_GE(run.out.size(), expected.size()) << run.out;
  EXPECT_EQ(run.out.substr(run.out.size() - expected.size()), expected) << "the arm line comes last:\n"
                                                                        << run.out;
  EXPECT_LT(run.out.find("plant: "), run.out.find("arm: "));
  EXPECT_LT(run.out.find("tool: "), run.out.find("arm: "));
}

TEST_F(ArmDryRunTest, CommandLineDomainAppliesAndTheTimeoutDefaultsTo30) {
  const LauncherRun run =
      dry_run("arm: {when: ready}\nprocesses:\n  - {name: plant, exec: /bin/echo}\n", {"--domain", "7"});
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_NE(run.out.find(vehicle_ctl_path() + " arm --wait-ready 30 --sender pf-launch --domain 7\n"),
            std::string::npos)
      << run.out;
  EXPECT_EQ(run.out.find("--vehicle"), std::string::npos) << "no vehicle declared: " << run.out;
}

TEST_F(ArmDryRunTest, NoArmKeyNoArmProcess) {
  const LauncherRun run = dry_run("processes:\n  - {name: plant, exec: /bin/echo}\n");
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_EQ(run.out.find("arm: "), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("pf-vehicle-ctl"), std::string::npos) << run.out;
}

TEST(LaunchArmHelp, DocumentsTheKey) {
  const TempDir dir;
  const LauncherRun run = run_launcher({"--help"}, dir.path());
  EXPECT_EQ(run.exit_status, 0);
  for (const std::string part :
       {"arm: {when: ready, timeout_s: 30}", "pf-vehicle-ctl arm --wait-ready TIMEOUT_S",
        "arm: vehicle armed", "arm: failed (see RUN_DIR/arm.log)"})
    EXPECT_NE(run.out.find(part), std::string::npos) << part;
}

// ---- how the supervisor reports it ----

// supervise() as pf-launch runs it: its signals blocked, its log in RUN_DIR/launch.log (which the
// children below read to know the supervisor has handled the arm's exit).
class ArmSupervisionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sigset_t set;
    sigemptyset(&set);
    pthread_sigmask(SIG_BLOCK, &set, &saved_mask_);
    block_supervisor_signals();
  }
  void TearDown() override { pthread_sigmask(SIG_SETMASK, &saved_mask_, nullptr); }

  static ResolvedProcess shell(const std::string& name, const std::string& script, bool required = false,
                               ProcessRole role = ProcessRole::Declared) {
    ResolvedProcess p;
    p.name = name;
    p.role = role;
    p.exec_path = "/bin/sh";
    p.argv = {"/bin/sh", "-c", script};
    p.required = required;
    return p;
  }

  // A required main that ends the launch (status 0) once the supervisor logged the arm's outcome.
  static ResolvedProcess main_after_arm_line() {
    return shell("main", "while ! grep -q 'arm: ' \"$PF_RUN_DIR/launch.log\"; do sleep 0.01; done; exit 0",
                 true);
  }

  SupervisorResult run(const std::vector<ResolvedProcess>& processes) {
    auto logger = std::make_shared<spdlog::logger>(
        "test-launch",
        std::make_shared<spdlog::sinks::basic_file_sink_mt>((dir_.path() / "launch.log").string()));
    logger->set_level(spdlog::level::info);
    logger->flush_on(spdlog::level::info);
    return supervise(processes, dir_.path().string(), *logger);
  }

  std::string launch_log() const { return read_file(dir_.path() / "launch.log"); }
  std::string arm_log() const { return (dir_.path() / "arm.log").string(); }

  const ProcessOutcome& outcome(const SupervisorResult& r, const std::string& name) const {
    const auto it =
        std::find_if(r.processes.begin(), r.processes.end(), [&](const auto& p) { return p.name == name; });
    if (it == r.processes.end()) throw std::runtime_error("no process " + name);
    return *it;
  }

  TempDir dir_;
  sigset_t saved_mask_{};
};

TEST_F(ArmSupervisionTest, ArmedIsLoggedAndTheLaunchSucceeds) {
  const SupervisorResult r =
      run({main_after_arm_line(), shell("arm", "echo armed", false, ProcessRole::Arm)});
  EXPECT_EQ(count(launch_log(), "arm: vehicle armed"), 1u) << launch_log();
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_TRUE(r.failures.empty());
  EXPECT_FALSE(outcome(r, "arm").failed);
  EXPECT_EQ(read_file(arm_log()), "armed\n");
}

TEST_F(ArmSupervisionTest, AFailedArmIsLoggedOnceAndDoesNotStopTheOthers) {
  const SupervisorResult r = run(
      {main_after_arm_line(), shell("arm", "echo 'vehicle 1: ARM from pf-launch refused: not ready'; exit 1",
                                    false, ProcessRole::Arm)});
  const std::string line = "arm: failed (see " + arm_log() + ")";
  EXPECT_EQ(count(launch_log(), line), 1u) << launch_log();
  // main ran on after the arm's exit and ended the launch itself.
  const ProcessOutcome& main = outcome(r, "main");
  ASSERT_EQ(main.runs.size(), 1u);
  EXPECT_EQ(main.runs[0].exit_code, 0);
  EXPECT_FALSE(main.runs[0].stopped_by_launcher);
  EXPECT_EQ(r.stop_reason, "required process 'main' exited with status 0");
  // ... and the launch still says the arming failed.
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_EQ(r.failures, std::vector<std::string>{line});
  EXPECT_TRUE(outcome(r, "arm").failed);
  EXPECT_NE(read_file(arm_log()).find("refused: not ready"), std::string::npos);
}

TEST_F(ArmSupervisionTest, AnArmStoppedWithTheLaunchIsNotAFailure) {
  const SupervisorResult r =
      run({shell("main", "while [ ! -f \"$PF_RUN_DIR/arm.started\" ]; do sleep 0.01; done; exit 0", true),
           shell("arm", "touch \"$PF_RUN_DIR/arm.started\"; exec sleep 1000", false, ProcessRole::Arm)});
  EXPECT_EQ(count(launch_log(), "arm: stopped before the vehicle was armed"), 1u) << launch_log();
  EXPECT_EQ(launch_log().find("arm: failed"), std::string::npos) << launch_log();
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_TRUE(outcome(r, "arm").runs.at(0).stopped_by_launcher);
}

// ---- end to end, with the real pf-vehicle-ctl ----

TEST(LaunchArmRun, NoVehicleFailsTheArmButNotTheLaunchsOtherProcesses) {
  const TempDir dir;
  const fs::path run_dir = dir.path() / "run";
  write_file(
      dir.path() / "launch.yaml",
      "domain: " + std::to_string(kNoVehicleDomain) +
          "\narm: {when: ready, timeout_s: 1}\n"
          "processes:\n"
          "  - name: main\n    exec: /bin/sh\n    required: true\n    pass_common: false\n"
          "    args: ['-c', 'while ! grep -q \"arm: \" \"$PF_RUN_DIR/launch.log\"; do sleep 0.05; done; "
          "touch \"$PF_RUN_DIR/main.survived\"']\n");
  const LauncherRun run =
      run_launcher({(dir.path() / "launch.yaml").string(), "--run-dir", run_dir.string()}, dir.path());
  EXPECT_EQ(run.exit_status, 1) << run.out << run.err;
  const std::string log = read_file(run_dir / "launch.log");
  EXPECT_NE(log.find("arm: failed (see " + (run_dir / "arm.log").string() + ")"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(run_dir / "main.survived")) << log;
  const std::string arm_log = read_file(run_dir / "arm.log");
  EXPECT_NE(arm_log.find("no vehicle 1 on domain " + std::to_string(kNoVehicleDomain)), std::string::npos)
      << arm_log;
  const auto summary = nlohmann::json::parse(read_file(run_dir / "summary.json"));
  EXPECT_EQ(summary["stop_reason"], "required process 'main' exited with status 0") << summary.dump();
}

}  // namespace
}  // namespace pf::launch::test
