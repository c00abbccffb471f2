#pragma once
// fork/exec of the project's programs for the replay tests; each child is stopped by its PID.
#include <chrono>
#include <filesystem>
#include <string>
#include <sys/types.h>
#include <vector>

#include "test_files.hpp"

namespace pf::replay_test {

using pf::test::bin;
using pf::test::fresh_dir;
using pf::test::read_file;
using pf::test::source;
using pf::test::source_root;

class ChildProcess {
public:
    // Starts argv[0] (a path) with stdout and stderr redirected to the given files.
    ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& out_file,
                 const std::filesystem::path& err_file);
    ~ChildProcess();  // SIGINT, then SIGKILL, if still running
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    // Exit code once it ended within `timeout`; -1 on timeout (the child is then stopped), 128+N
    // when killed by signal N.
    int wait(std::chrono::seconds timeout);
    void stop();
    pid_t pid() const { return pid_; }

private:
    pid_t pid_ = -1;
    bool reaped_ = false;
    int status_ = -1;
};

// Runs to completion and returns {exit code, stdout}.
struct RunResult {
    int exit_code = -1;
    std::string out;
    std::string err;
};
RunResult run(const std::vector<std::string>& argv, const std::filesystem::path& work_dir, std::chrono::seconds timeout);

}  // namespace pf::replay_test
