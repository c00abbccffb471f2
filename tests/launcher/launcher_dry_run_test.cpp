// --dry-run shows the fully resolved command lines: ${var}, --domain, --vehicle, --config.
#include <gtest/gtest.h>

#include "launcher_harness.hpp"

namespace pf::launch::test {
namespace {

namespace fs = std::filesystem;

class DryRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_file(dir_.path() / "plant.yaml", "rate_hz: 100\n");
    write_file(dir_.path() / "launch.yaml",
               "name: square\n"
               "domain: 4\n"
               "vehicle: 3\n"
               "vars: {profile: lab}\n"
               "processes:\n"
               "  - name: plant\n"
               "    exec: /bin/echo\n"
               "    args: ['--profile', '${profile}', 'literal-$${kept}']\n"
               "    config: plant.yaml\n"
               "  - name: tool\n"
               "    exec: /bin/echo\n"
               "    args: ['${profile}-only']\n"
               "    pass_common: false\n");
  }

  std::string line_of(const std::string& out, const std::string& process) const {
    const auto start = out.find(process + ": ");
    if (start == std::string::npos) return {};
    return out.substr(start, out.find('\n', start) - start);
  }

  LauncherRun dry_run(std::vector<std::string> extra = {}) const {
    std::vector<std::string> args{(dir_.path() / "launch.yaml").string(), "--dry-run", "--run-dir",
                                  run_dir().string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_launcher(args, dir_.path());
  }

  fs::path run_dir() const { return dir_.path() / "run"; }

  TempDir dir_;
};

TEST_F(DryRunTest, UsesFileDefaults) {
  const LauncherRun run = dry_run();
  ASSERT_EQ(run.exit_status, 0) << run.err;
  const std::string plant = line_of(run.out, "plant");
  EXPECT_EQ(plant, "plant: PF_RUN_DIR=" + run_dir().string() +
                       " /bin/echo --profile lab 'literal-${kept}' --config " +
                       (dir_.path() / "plant.yaml").string() + " --domain 4 --vehicle 3");
  EXPECT_EQ(line_of(run.out, "tool"), "tool: PF_RUN_DIR=" + run_dir().string() + " /bin/echo lab-only");
  EXPECT_FALSE(fs::exists(run_dir())) << "--dry-run must not create the run directory";
}

TEST(DryRunRealtime, RealtimeKeyBecomesTheEnvironmentTheProcessAppliesItself) {
  TempDir dir;
  write_file(dir.path() / "launch.yaml",
             "processes:\n"
             "  - name: controller\n"
             "    exec: /bin/echo\n"
             "    realtime: {fifo_priority: 80, lock_memory: true}\n");
  const LauncherRun run = run_launcher(
      {(dir.path() / "launch.yaml").string(), "--dry-run", "--run-dir", (dir.path() / "run").string()},
      dir.path());
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_NE(run.out.find("PF_RT_FIFO_PRIORITY=80 PF_RT_LOCK_MEMORY=1 /bin/echo"), std::string::npos)
      << run.out;
}

TEST_F(DryRunTest, CommandLineOverridesVarsAndDomain) {
  const LauncherRun run = dry_run({"--var", "profile=sim", "--domain", "7"});
  ASSERT_EQ(run.exit_status, 0) << run.err;
  const std::string plant = line_of(run.out, "plant");
  EXPECT_NE(plant.find("--profile sim "), std::string::npos) << plant;
  EXPECT_NE(plant.find("--domain 7"), std::string::npos) << plant;
  EXPECT_EQ(run.out.find("lab"), std::string::npos) << run.out;
  EXPECT_NE(line_of(run.out, "tool").find("sim-only"), std::string::npos) << run.out;
}

TEST_F(DryRunTest, OptionsMayPrecedeTheLaunchFile) {
  const LauncherRun run = run_launcher({"--var", "profile=field", "--dry-run", "--run-dir",
                                        run_dir().string(), (dir_.path() / "launch.yaml").string()},
                                       dir_.path());
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_NE(line_of(run.out, "plant").find("--profile field "), std::string::npos) << run.out;
}

TEST_F(DryRunTest, ConfigFallsBackToRoot) {
  const TempDir root;
  fs::create_directories(root.path() / "services");
  write_file(root.path() / "services" / "shared.yaml", "x: 1\n");
  write_file(dir_.path() / "launch.yaml",
             "processes:\n  - name: p\n    exec: /bin/echo\n    config: services/shared.yaml\n");
  const LauncherRun run = dry_run({"--root", root.path().string()});
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_NE(run.out.find("--config " + (root.path() / "services" / "shared.yaml").string()),
            std::string::npos)
      << run.out;
}

TEST_F(DryRunTest, OmittedProcessesAreNotStartedAndAnUnknownNameIsRefused) {
  const LauncherRun run = dry_run({"--omit", "tool"});
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_FALSE(line_of(run.out, "plant").empty()) << run.out;
  EXPECT_TRUE(line_of(run.out, "tool").empty()) << run.out;

  const LauncherRun typo = dry_run({"--omit", "logger"});
  EXPECT_NE(typo.exit_status, 0);
  EXPECT_NE(typo.err.find("--omit logger: no process of that name (plant, tool)"), std::string::npos)
      << typo.err;
}

}  // namespace
}  // namespace pf::launch::test
