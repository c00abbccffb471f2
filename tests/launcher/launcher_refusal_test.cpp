// Launch files and command lines that pf-launch must refuse (exit 2) before starting anything.
#include <gtest/gtest.h>

#include "launcher_harness.hpp"

namespace pf::launch::test {
namespace {

namespace fs = std::filesystem;

struct BadFileCase {
  std::string label;
  std::string yaml;
  std::vector<std::string> expected_in_stderr;
};

// Every case also declares a process that would leave a marker if it were ever started.
const std::string kMarkerProcess =
    "  - name: marker\n    exec: /bin/sh\n    args: ['-c', 'touch \"$PF_RUN_DIR/started\"']\n";

std::vector<BadFileCase> bad_file_cases() {
  return {
      {"SyntaxError", "processes:\n" + kMarkerProcess + "  - name: [unclosed\n", {"bad.yaml:", "YAML syntax error"}},
      {"MissingProcesses", "name: nothing\ndomain: 0\n", {"processes: missing required key"}},
      {"EmptyProcesses", "processes: []\n", {"processes: expected a non-empty list"}},
      {"UnknownTopLevelKey", "domian: 3\nprocesses:\n" + kMarkerProcess, {"domian: unknown key"}},
      {"UnknownProcessKey",
       "processes:\n" + kMarkerProcess + "    respwan: true\n",
       {"bad.yaml:5:", "processes[0].respwan: unknown key 'respwan'"}},
      {"WrongTypeBool", "processes:\n" + kMarkerProcess + "    respawn: maybe\n",
       {"processes[0].respawn: expected true or false, got 'maybe'"}},
      {"WrongTypeArgs", "processes:\n  - name: a\n    exec: /bin/sh\n    args: {x: 1}\n",
       {"processes[0].args: expected a list of strings"}},
      {"RealtimePriorityOutOfRange", "processes:\n" + kMarkerProcess + "    realtime: {fifo_priority: 120}\n",
       {"processes[0].realtime.fifo_priority: must be between 1 and 99, got 120"}},
      {"RealtimeUnknownKey", "processes:\n" + kMarkerProcess + "    realtime: {nice: 5}\n",
       {"processes[0].realtime.nice: unknown key 'nice'"}},
      {"DomainOutOfRange", "domain: 999\nprocesses:\n" + kMarkerProcess, {"domain: must be between 0 and 232"}},
      {"DuplicateName", "processes:\n" + kMarkerProcess + kMarkerProcess,
       {"processes[1].name: duplicate process name 'marker' (first used by processes[0])"}},
      {"InvalidName", "processes:\n  - name: Main\n    exec: /bin/true\n", {"processes[0].name: 'Main' is not a valid"}},
      {"MissingExecKey", "processes:\n" + kMarkerProcess + "  - name: noexec\n",
       {"processes[1].exec: missing required key"}},
      {"ExecNotFound", "processes:\n" + kMarkerProcess + "  - name: ghost\n    exec: pf-definitely-not-installed\n",
       {"processes[1].exec: cannot find executable 'pf-definitely-not-installed'"}},
      {"AbsoluteExecNotFound", "processes:\n" + kMarkerProcess + "  - name: ghost\n    exec: /nonexistent/pf-x\n",
       {"processes[1].exec: cannot find executable '/nonexistent/pf-x'"}},
      {"ConfigNotFound", "processes:\n" + kMarkerProcess + "    config: no/such/config.yaml\n",
       {"processes[0].config: config file not found"}},
      {"UnknownVar", "processes:\n" + kMarkerProcess + "  - name: v\n    exec: /bin/echo\n    args: ['ok', '${nope}']\n",
       {"processes[1].args[1]: unknown variable '${nope}'"}},
      {"UnterminatedVar", "processes:\n  - name: v\n    exec: /bin/echo\n    args: ['${open']\n",
       {"processes[0].args[0]: unterminated '${'"}},
      {"DuplicateKey", "processes:\n" + kMarkerProcess + "    required: true\n    required: false\n",
       {"processes[0].required: key appears more than once"}},
      {"NotAMapping", "- just\n- a list\n", {"expected a mapping at the top level"}},
  };
}

class BadLaunchFileTest : public ::testing::TestWithParam<BadFileCase> {};

TEST_P(BadLaunchFileTest, IsRefusedWithKeyPathBeforeStartingAnything) {
  const TempDir dir;
  const fs::path file = dir.path() / "bad.yaml";
  const fs::path run_dir = dir.path() / "run";
  write_file(file, GetParam().yaml);
  const LauncherRun run = run_launcher({file.string(), "--run-dir", run_dir.string()}, dir.path());
  EXPECT_EQ(run.exit_status, 2) << run.out << run.err;
  for (const auto& expected : GetParam().expected_in_stderr)
    EXPECT_NE(run.err.find(expected), std::string::npos) << "missing '" << expected << "' in: " << run.err;
  EXPECT_NE(run.err.find(file.string()), std::string::npos) << "the file must be named: " << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << "one-line error expected: " << run.err;
  EXPECT_FALSE(fs::exists(run_dir)) << "nothing may start for a refused file";
}

INSTANTIATE_TEST_SUITE_P(Launcher, BadLaunchFileTest, ::testing::ValuesIn(bad_file_cases()),
                         [](const ::testing::TestParamInfo<BadFileCase>& info) { return info.param.label; });

TEST(LauncherCommandLine, MalformedVarIsRefused) {
  const TempDir dir;
  const fs::path file = dir.path() / "ok.yaml";
  write_file(file, "processes:\n  - name: a\n    exec: /bin/true\n");
  const LauncherRun run = run_launcher({file.string(), "--var", "novalue", "--dry-run"}, dir.path());
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_NE(run.err.find("--var 'novalue': expected KEY=VALUE"), std::string::npos) << run.err;
}

TEST(LauncherCommandLine, MissingLaunchFileIsRefused) {
  const TempDir dir;
  const fs::path file = dir.path() / "absent.yaml";
  const LauncherRun run = run_launcher({file.string(), "--dry-run"}, dir.path());
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_NE(run.err.find(file.string() + ": cannot open launch file"), std::string::npos) << run.err;
}

TEST(LauncherCommandLine, HelpDocumentsTheFormat) {
  const TempDir dir;
  const LauncherRun run = run_launcher({"--help"}, dir.path());
  EXPECT_EQ(run.exit_status, 0);
  for (const std::string key : {"--run-dir", "--dry-run", "--var", "processes:", "respawn_max", "stop_timeout_s",
                                "pass_common", "PF_RUN_DIR"})
    EXPECT_NE(run.out.find(key), std::string::npos) << key;
}

}  // namespace
}  // namespace pf::launch::test
