// The launch file's `network:` key and pf-launch --host: one file for a lab of several hosts, each
// host starting its own share with the lab network's environment.
#include <gtest/gtest.h>

#include "launcher_harness.hpp"

namespace pf::launch::test {
namespace {

namespace fs = std::filesystem;

const std::string kLab =
    "vars: {kind: lab, g: 10.9.0.2}\n"
    "network:\n  kind: ${kind}\n  discovery: ['${g}:11811', '10.9.0.3:11811']\n"
    "  hosts: {ground: '${g}', vehicle: 10.9.0.3}\n"
    "arm: {when: ready, host: ground}\n"
    "processes:\n"
    "  - {name: controller, host: ground, exec: /bin/echo}\n"
    "  - {name: plant, host: vehicle, exec: /bin/echo, env: {PF_DDS_ADDRESS: 10.9.0.99}}\n";

class NetworkDryRun : public ::testing::Test {
 protected:
  LauncherRun dry_run(const std::string& yaml, std::vector<std::string> extra = {}) const {
    write_file(dir_.path() / "launch.yaml", yaml);
    std::vector<std::string> args{(dir_.path() / "launch.yaml").string(), "--dry-run", "--run-dir",
                                  (dir_.path() / "run").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_launcher(args, dir_.path());
  }
  TempDir dir_;
};

TEST_F(NetworkDryRun, EachHostStartsItsShareWithTheLabEnvironment) {
  const LauncherRun ground = dry_run(kLab, {"--host", "ground"});
  ASSERT_EQ(ground.exit_status, 0) << ground.err;
  EXPECT_NE(ground.out.find("controller: "), std::string::npos) << ground.out;
  EXPECT_NE(ground.out.find("arm: "), std::string::npos) << "the ARM runs on its host: " << ground.out;
  EXPECT_EQ(ground.out.find("plant: "), std::string::npos)
      << "the vehicle's process is not started here: " << ground.out;
  EXPECT_NE(ground.out.find("PF_DDS_NETWORK=lab PF_DDS_ADDRESS=10.9.0.2 "
                            "PF_DDS_DISCOVERY_SERVERS=10.9.0.2:11811,10.9.0.3:11811"),
            std::string::npos)
      << ground.out;

  const LauncherRun vehicle = dry_run(kLab, {"--host", "vehicle"});
  ASSERT_EQ(vehicle.exit_status, 0) << vehicle.err;
  EXPECT_NE(vehicle.out.find("plant: "), std::string::npos) << vehicle.out;
  EXPECT_EQ(vehicle.out.find("arm: "), std::string::npos) << vehicle.out;
  EXPECT_EQ(vehicle.out.find("controller: "), std::string::npos) << vehicle.out;
  // A process's own env comes after the network's, so it can override it.
  EXPECT_LT(vehicle.out.find("PF_DDS_ADDRESS=10.9.0.3"), vehicle.out.find("PF_DDS_ADDRESS=10.9.0.99"))
      << vehicle.out;
}

TEST_F(NetworkDryRun, OnLoopbackTheSplitStaysAndNoNetworkEnvironmentIsSet) {
  const LauncherRun run = dry_run(kLab, {"--host", "ground", "--var", "kind=loopback"});
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_NE(run.out.find("controller: "), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("PF_DDS_NETWORK"), std::string::npos) << run.out;
}

struct BadNetwork {
  std::string label, yaml;
  std::vector<std::string> args;
  std::string expected;
};

class BadNetworkTest : public NetworkDryRun, public ::testing::WithParamInterface<BadNetwork> {};

TEST_P(BadNetworkTest, IsRefusedNamingTheKeyBeforeStartingAnything) {
  const auto& c = GetParam();
  const LauncherRun run = dry_run(c.yaml, c.args);
  EXPECT_EQ(run.exit_status, 2) << run.out;
  EXPECT_NE(run.err.find(c.expected), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one line: " << run.err;
}

std::vector<BadNetwork> bad_cases() {
  const std::string placed = "network: {hosts: {a: 10.0.0.1}}\n";
  return {
      {"NoHostGiven",
       kLab,
       {},
       "network.hosts: places processes on hosts ground, vehicle: start each with --host NAME"},
      {"UnknownHostGiven", kLab, {"--host", "mocap"}, "--host mocap is not one of ground, vehicle"},
      {"HostWithoutHosts",
       "processes:\n  - {name: p, exec: /bin/echo}\n",
       {"--host", "a"},
       "the file has no network.hosts"},
      {"ProcessWithoutHost",
       placed + "processes:\n  - {name: p, exec: /bin/echo}\n",
       {"--host", "a"},
       "processes[0].host: missing: network.hosts places every process on a host (a)"},
      {"ProcessOnUnknownHost",
       placed + "processes:\n  - {name: p, exec: /bin/echo, host: b}\n",
       {"--host", "a"},
       "processes[0].host: unknown host 'b' (network.hosts: a)"},
      {"ArmWithoutHost",
       placed + "arm: {when: ready}\nprocesses:\n  - {name: p, exec: /bin/echo, host: a}\n",
       {"--host", "a"},
       "arm.host: missing"},
      {"BadKind",
       "network: {kind: wifi, hosts: {a: 10.0.0.1}}\nprocesses:\n  - {name: p, exec: /bin/echo, host: a}\n",
       {"--host", "a"},
       "network.kind: 'wifi': expected loopback or lab"},
      {"LabWithoutDiscovery",
       "network: {kind: lab, hosts: {a: 10.0.0.1}}\nprocesses:\n  - {name: p, exec: /bin/echo, host: a}\n",
       {"--host", "a"},
       "network.discovery: the lab network needs its discovery servers"},
      {"UnknownNetworkKey",
       "network: {kind: lab, hostz: {}}\nprocesses:\n  - {name: p, exec: /bin/echo}\n",
       {},
       "unknown key 'hostz'"},
  };
}

INSTANTIATE_TEST_SUITE_P(Launcher, BadNetworkTest, ::testing::ValuesIn(bad_cases()),
                         [](const ::testing::TestParamInfo<BadNetwork>& info) { return info.param.label; });

}  // namespace
}  // namespace pf::launch::test
