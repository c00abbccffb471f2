// Black-box tests of pf-launch supervising /bin/sh children. Children coordinate through
// files in PF_RUN_DIR instead of sleeps, so the outcome never depends on scheduling.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "launcher_harness.hpp"

namespace pf::launch::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A child that reports it is up, then idles until stopped. `exec` makes the sleep the PID
// the launcher knows, so stopping it leaves no orphaned grandchild behind.
std::string idle_worker(const std::string& name) {
  return "  - name: " + name +
         "\n"
         "    exec: /bin/sh\n"
         "    args: ['-c', 'echo output-from-" +
         name + "; touch \"$PF_RUN_DIR/" + name + ".ready\"; exec sleep 1000']\n";
}

// A required child that waits until the named workers are up, then exits with `status`.
std::string required_main(const std::vector<std::string>& wait_for, int status) {
  std::string condition;
  for (const auto& name : wait_for)
    condition += std::string(condition.empty() ? "" : " || ") + "[ ! -f \"$PF_RUN_DIR/" + name + ".ready\" ]";
  return "  - name: main\n"
         "    exec: /bin/sh\n"
         "    required: true\n"
         "    args: ['-c', 'while " +
         condition + "; do sleep 0.01; done; echo main-done; exit " + std::to_string(status) + "']\n";
}

json read_summary(const fs::path& run_dir) { return json::parse(read_file(run_dir / "summary.json")); }

json process_entry(const json& summary, const std::string& name) {
  for (const auto& entry : summary.at("processes"))
    if (entry.at("name") == name) return entry;
  throw std::runtime_error("summary.json has no process " + name);
}

class LauncherRunTest : public ::testing::Test {
 protected:
  fs::path launch_file() const { return dir_.path() / "test.yaml"; }
  fs::path run_dir() const { return dir_.path() / "run"; }
  void write_launch(const std::string& text) const { write_file(launch_file(), text); }
  LauncherRun launch(std::vector<std::string> extra = {}) const {
    std::vector<std::string> args{launch_file().string(), "--run-dir", run_dir().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_launcher(args, dir_.path());
  }

  TempDir dir_;
};

TEST_F(LauncherRunTest, RequiredExitZeroStopsOthersAndSucceeds) {
  write_launch("name: lockstep\nprocesses:\n" + idle_worker("alpha") + idle_worker("beta") +
               required_main({"alpha", "beta"}, 0));
  const LauncherRun run = launch();
  ASSERT_EQ(run.exit_status, 0) << run.out << run.err;

  EXPECT_NE(read_file(run_dir() / "alpha.log").find("output-from-alpha"), std::string::npos);
  EXPECT_NE(read_file(run_dir() / "beta.log").find("output-from-beta"), std::string::npos);
  EXPECT_NE(read_file(run_dir() / "main.log").find("main-done"), std::string::npos);
  EXPECT_NE(read_file(run_dir() / "launch.log").find("started 'alpha' pid"), std::string::npos);

  const json summary = read_summary(run_dir());
  ASSERT_EQ(summary.at("processes").size(), 3u);
  EXPECT_EQ(summary.at("exit_status"), 0);
  for (const std::string name : {"alpha", "beta"}) {
    const json worker = process_entry(summary, name);
    EXPECT_TRUE(worker.at("stopped_by_launcher").get<bool>()) << name;
    EXPECT_FALSE(worker.at("failed").get<bool>()) << name;
    EXPECT_EQ(worker.at("signal"), SIGTERM) << name;
    ASSERT_EQ(worker.at("pids").size(), 1u);
    EXPECT_FALSE(process_exists(worker.at("pids")[0].get<pid_t>())) << name;
  }
  const json main_entry = process_entry(summary, "main");
  EXPECT_EQ(main_entry.at("exit_code"), 0);
  EXPECT_FALSE(main_entry.at("stopped_by_launcher").get<bool>());
}

TEST_F(LauncherRunTest, SummaryHoldsEachRunsCpuTimeAndPeakMemory) {
  write_launch(
      "processes:\n"
      "  - name: busy\n"
      "    exec: /bin/sh\n"
      "    args: ['-c', 'i=0; while [ $i -lt 300000 ]; do i=$((i+1)); done']\n"
      "    required: true\n");
  const LauncherRun run = launch();
  ASSERT_EQ(run.exit_status, 0) << run.out << run.err;
  const json busy = process_entry(read_summary(run_dir()), "busy").at("runs").at(0);
  EXPECT_GT(busy.at("cpu_user_s").get<double>() + busy.at("cpu_system_s").get<double>(), 0.01) << busy.dump();
  EXPECT_GT(busy.at("max_rss_kib").get<long>(), 0) << busy.dump();
}

TEST_F(LauncherRunTest, RequiredExitNonZeroFailsAndNamesProcess) {
  write_launch("processes:\n" + idle_worker("alpha") + required_main({"alpha"}, 3));
  const LauncherRun run = launch();
  EXPECT_EQ(run.exit_status, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("process 'main' exited with status 3; see " + (run_dir() / "main.log").string()),
            std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("'alpha'"), std::string::npos) << "a stopped process is not a failure: " << run.err;
  const json summary = read_summary(run_dir());
  EXPECT_TRUE(process_entry(summary, "main").at("failed").get<bool>());
  EXPECT_TRUE(process_entry(summary, "alpha").at("stopped_by_launcher").get<bool>());
}

TEST_F(LauncherRunTest, NonRequiredFailureFailsLaunch) {
  write_launch(
      "processes:\n"
      "  - name: good\n    exec: /bin/sh\n    args: ['-c', 'exit 0']\n"
      "  - name: bad\n    exec: /bin/sh\n    args: ['-c', 'echo about-to-fail; exit 4']\n");
  const LauncherRun run = launch();
  EXPECT_EQ(run.exit_status, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("process 'bad' exited with status 4"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("'good'"), std::string::npos) << run.err;
  EXPECT_NE(read_file(run_dir() / "bad.log").find("about-to-fail"), std::string::npos);
}

TEST_F(LauncherRunTest, AllCleanExitsWithoutRequiredProcessSucceed) {
  write_launch(
      "processes:\n"
      "  - name: one\n    exec: /bin/sh\n    args: ['-c', 'exit 0']\n"
      "  - name: two\n    exec: /bin/sh\n    args: ['-c', 'exit 0']\n");
  const LauncherRun run = launch();
  EXPECT_EQ(run.exit_status, 0) << run.out << run.err;
  EXPECT_EQ(read_summary(run_dir()).at("stop_reason"), "all processes exited");
}

TEST_F(LauncherRunTest, RespawnRestartsExactlyRespawnMaxTimes) {
  write_launch(
      "processes:\n"
      "  - name: flaky\n    exec: /bin/sh\n    args: ['-c', 'echo attempt; exit 1']\n"
      "    respawn: true\n    respawn_max: 2\n");
  const LauncherRun run = launch();
  EXPECT_EQ(run.exit_status, 1) << run.out << run.err;
  const auto lines = read_lines(run_dir() / "flaky.log");
  EXPECT_EQ(std::count(lines.begin(), lines.end(), "attempt"), 3) << "1 start + 2 respawns, log appended";
  const json flaky = process_entry(read_summary(run_dir()), "flaky");
  EXPECT_EQ(flaky.at("pids").size(), 3u);
  EXPECT_EQ(flaky.at("respawns"), 2);
  EXPECT_NE(run.err.find("process 'flaky' exited with status 1"), std::string::npos) << run.err;
}

TEST_F(LauncherRunTest, RespawnedProcessThatRecoversIsNotAFailure) {
  write_launch(
      "processes:\n"
      "  - name: recovers\n    exec: /bin/sh\n"
      "    args: ['-c', 'echo attempt >> \"$PF_RUN_DIR/attempts\"; [ $(wc -l < \"$PF_RUN_DIR/attempts\") -ge "
      "3 ]']\n"
      "    respawn: true\n    respawn_max: 5\n");
  const LauncherRun run = launch();
  EXPECT_EQ(run.exit_status, 0) << run.out << run.err;
  EXPECT_EQ(read_lines(run_dir() / "attempts").size(), 3u);
  EXPECT_EQ(process_entry(read_summary(run_dir()), "recovers").at("exit_code"), 0);
}

class StopSignalTest : public LauncherRunTest, public ::testing::WithParamInterface<int> {};

TEST_P(StopSignalTest, StopsAllChildrenInReverseOrder) {
  write_launch("processes:\n" + idle_worker("first") + idle_worker("second"));
  const pid_t launcher =
      start_launcher({launch_file().string(), "--run-dir", run_dir().string()}, dir_.path());
  ASSERT_TRUE(wait_for_file(run_dir() / "first.ready", launcher));
  ASSERT_TRUE(wait_for_file(run_dir() / "second.ready", launcher));
  ASSERT_EQ(::kill(launcher, GetParam()), 0);
  const LauncherRun run = wait_launcher(launcher, dir_.path());
  EXPECT_EQ(run.exit_status, 0) << run.out << run.err;

  const json summary = read_summary(run_dir());
  for (const std::string name : {"first", "second"}) {
    const json entry = process_entry(summary, name);
    EXPECT_TRUE(entry.at("stopped_by_launcher").get<bool>()) << name;
    ASSERT_EQ(entry.at("pids").size(), 1u) << name;
    EXPECT_FALSE(process_exists(entry.at("pids")[0].get<pid_t>())) << name;
  }
  const std::string log = read_file(run_dir() / "launch.log");
  const auto stop_second = log.find("stopping 'second'");
  const auto stop_first = log.find("stopping 'first'");
  ASSERT_NE(stop_second, std::string::npos) << log;
  ASSERT_NE(stop_first, std::string::npos) << log;
  EXPECT_LT(stop_second, stop_first) << "stop order must be the reverse of start order";
}

INSTANTIATE_TEST_SUITE_P(Launcher, StopSignalTest, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return info.param == SIGINT ? std::string("Sigint") : std::string("Sigterm");
                         });

TEST_F(LauncherRunTest, ChildIgnoringSigtermIsKilledAfterStopTimeout) {
  write_launch(
      "processes:\n"
      "  - name: stubborn\n    exec: /bin/sh\n    stop_timeout_s: 0.2\n"
      "    args: ['-c', 'trap \"\" TERM; touch \"$PF_RUN_DIR/stubborn.ready\"; while :; do sleep 0.05; "
      "done']\n" +
      required_main({"stubborn"}, 0));
  const LauncherRun run = launch();
  EXPECT_EQ(run.exit_status, 0) << run.out << run.err;
  const json stubborn = process_entry(read_summary(run_dir()), "stubborn");
  EXPECT_EQ(stubborn.at("signal"), SIGKILL);
  EXPECT_TRUE(stubborn.at("runs")[0].at("killed_after_timeout").get<bool>());
  EXPECT_TRUE(stubborn.at("stopped_by_launcher").get<bool>());
}

TEST_F(LauncherRunTest, ChildrenGetRunDirAndDeclaredEnvironment) {
  write_launch(
      "vars: {word: hello}\n"
      "processes:\n"
      "  - name: show\n    exec: /bin/sh\n    env: {GREETING: '${word}-there'}\n"
      "    args: ['-c', 'echo \"dir=$PF_RUN_DIR greeting=$GREETING\"']\n");
  const LauncherRun run = launch();
  ASSERT_EQ(run.exit_status, 0) << run.out << run.err;
  EXPECT_NE(read_file(run_dir() / "show.log").find("dir=" + run_dir().string() + " greeting=hello-there"),
            std::string::npos)
      << read_file(run_dir() / "show.log");
}

TEST_F(LauncherRunTest, PrintsOneProgressLinePerStartAndExit) {
  write_launch("processes:\n  - name: quick\n    exec: /bin/sh\n    args: ['-c', 'exit 0']\n");
  const LauncherRun run = launch();
  ASSERT_EQ(run.exit_status, 0) << run.err;
  const json quick = process_entry(read_summary(run_dir()), "quick");
  const std::string pid = std::to_string(quick.at("pids")[0].get<int>());
  EXPECT_NE(run.out.find("started 'quick' pid " + pid), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("'quick' pid " + pid + " exited with status 0"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace pf::launch::test
