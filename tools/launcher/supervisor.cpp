#include "supervisor.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "child_process.hpp"

namespace pf::launch {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kRespawnBackoff{500};

struct ProcessState {
  const ResolvedProcess* spec = nullptr;
  ProcessOutcome outcome;
  pid_t running_pid = 0;
  int respawns_used = 0;
  std::optional<Clock::time_point> respawn_at;
  bool term_sent = false;
  bool kill_sent = false;
  std::optional<Clock::time_point> kill_deadline;
};

std::string describe_exit(const RunRecord& run) {
  if (run.exit_code) return "exited with status " + std::to_string(*run.exit_code);
  if (run.signal)
    return "was killed by signal " + std::to_string(*run.signal) + " (" + signal_name(*run.signal) + ")";
  return "ended in an unknown way";
}

class Supervisor {
 public:
  Supervisor(const std::vector<ResolvedProcess>& processes, const std::string& run_dir, spdlog::logger& log)
      : log_(log) {
    for (const auto& process : processes) {
      ProcessState state;
      state.spec = &process;
      state.outcome.name = process.name;
      state.outcome.required = process.required;
      state.outcome.log_path = (std::filesystem::path(run_dir) / (process.name + ".log")).string();
      states_.push_back(std::move(state));
    }
    run_dir_ = run_dir;
  }

  SupervisorResult run() {
    for (std::size_t i = 0; i < states_.size() && !shutting_down_; ++i) {
      start(states_[i]);
      // A required process may already have died or a signal arrived; honour it before starting more.
      drain_pending(Clock::now());
    }
    while (!finished()) {
      wait_for_event();
      const auto now = Clock::now();
      reap(now);
      respawn_due(now);
      if (shutting_down_) advance_shutdown(now);
    }
    SupervisorResult result;
    for (auto& state : states_) result.processes.push_back(std::move(state.outcome));
    result.failures = failures_;
    result.stop_reason = stop_reason_.empty() ? "all processes exited" : stop_reason_;
    result.exit_status = failures_.empty() ? 0 : 1;
    return result;
  }

 private:
  void start(ProcessState& state) {
    SpawnRequest request;
    request.exec_path = state.spec->exec_path;
    request.argv = state.spec->argv;
    request.extra_env.emplace_back("PF_RUN_DIR", run_dir_);
    for (const auto& entry : state.spec->env) request.extra_env.push_back(entry);
    request.log_path = state.outcome.log_path;
    try {
      const pid_t pid = spawn_child(request);
      state.running_pid = pid;
      state.term_sent = false;
      state.kill_sent = false;
      state.kill_deadline.reset();
      RunRecord run;
      run.pid = pid;
      state.outcome.runs.push_back(run);
      log_.info("started '{}' pid {}{}", state.spec->name, pid,
                state.respawns_used > 0 ? " (respawn " + std::to_string(state.respawns_used) + ")" : "");
    } catch (const std::exception& error) {
      fail(state, "could not be started: " + std::string(error.what()));
      begin_shutdown("process '" + state.spec->name + "' could not be started");
    }
  }

  void fail(ProcessState& state, const std::string& how) {
    state.outcome.failed = true;
    state.outcome.failure = how;
    const std::string line = "process '" + state.spec->name + "' " + how + "; see " + state.outcome.log_path;
    failures_.push_back(line);
    log_.error("{}", line);
  }

  bool finished() const {
    for (const auto& state : states_)
      if (state.running_pid != 0 || (state.respawn_at && !shutting_down_)) return false;
    return true;
  }

  std::optional<Clock::time_point> next_deadline() const {
    std::optional<Clock::time_point> earliest;
    auto consider = [&](const std::optional<Clock::time_point>& t) {
      if (t && (!earliest || *t < *earliest)) earliest = t;
    };
    for (const auto& state : states_) {
      if (!shutting_down_) consider(state.respawn_at);
      if (state.running_pid != 0 && !state.kill_sent) consider(state.kill_deadline);
    }
    return earliest;
  }

  void wait_for_event() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGCHLD);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    const auto deadline = next_deadline();
    siginfo_t info{};
    int sig = -1;
    if (deadline) {
      const auto remaining = std::max(Clock::duration::zero(), *deadline - Clock::now());
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(remaining).count();
      timespec timeout{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
      sig = sigtimedwait(&set, &info, &timeout);
    } else {
      sig = sigwaitinfo(&set, &info);
    }
    if (sig == SIGINT || sig == SIGTERM) on_stop_signal(sig);
  }

  // Consumes signals that are already pending without blocking.
  void drain_pending(Clock::time_point now) {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGCHLD);
    timespec zero{0, 0};
    siginfo_t info{};
    for (;;) {
      const int sig = sigtimedwait(&set, &info, &zero);
      if (sig < 0) break;
      if (sig == SIGINT || sig == SIGTERM) on_stop_signal(sig);
    }
    reap(now);
    if (shutting_down_) advance_shutdown(now);
  }

  void on_stop_signal(int sig) {
    if (!shutting_down_) {
      log_.info("received {}; stopping all processes", signal_name(sig));
      begin_shutdown("launcher received " + signal_name(sig));
      return;
    }
    // A second request means the user does not want to wait for stop timeouts.
    log_.warn("received {} again; killing remaining processes now", signal_name(sig));
    for (auto& state : states_) {
      if (state.running_pid != 0 && !state.kill_sent) {
        ::kill(state.running_pid, SIGKILL);
        state.term_sent = true;
        state.kill_sent = true;
        log_.info("sent SIGKILL to '{}' pid {}", state.spec->name, state.running_pid);
      }
    }
  }

  void begin_shutdown(const std::string& reason) {
    if (shutting_down_) return;
    shutting_down_ = true;
    stop_reason_ = reason;
    for (auto& state : states_) state.respawn_at.reset();
    stop_cursor_ = states_.size();
  }

  // Stops one process at a time, last started first, so dependants go before what they depend on.
  void advance_shutdown(Clock::time_point now) {
    while (stop_cursor_ > 0) {
      ProcessState& state = states_[stop_cursor_ - 1];
      if (state.running_pid == 0) {
        --stop_cursor_;
        continue;
      }
      if (!state.term_sent) {
        ::kill(state.running_pid, SIGTERM);
        state.term_sent = true;
        state.kill_deadline = now + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(state.spec->stop_timeout_s));
        log_.info("stopping '{}' pid {} with SIGTERM (SIGKILL after {} s)", state.spec->name,
                  state.running_pid, state.spec->stop_timeout_s);
        return;
      }
      if (!state.kill_sent && state.kill_deadline && now >= *state.kill_deadline) {
        ::kill(state.running_pid, SIGKILL);
        state.kill_sent = true;
        log_.warn("'{}' pid {} did not stop within {} s; sent SIGKILL", state.spec->name, state.running_pid,
                  state.spec->stop_timeout_s);
      }
      return;
    }
  }

  void reap(Clock::time_point now) {
    for (auto& state : states_) {
      if (state.running_pid == 0) continue;
      int status = 0;
      pid_t got = 0;
      struct rusage usage {};
      do {
        got = ::wait4(state.running_pid, &status, WNOHANG, &usage);
      } while (got < 0 && errno == EINTR);
      if (got == 0) continue;
      RunRecord& run = state.outcome.runs.back();
      if (got > 0) {
        run.cpu_user_s = static_cast<double>(usage.ru_utime.tv_sec) + usage.ru_utime.tv_usec * 1e-6;
        run.cpu_system_s = static_cast<double>(usage.ru_stime.tv_sec) + usage.ru_stime.tv_usec * 1e-6;
        run.max_rss_kib = usage.ru_maxrss;
      }
      if (got < 0) {
        log_.error("waitpid for '{}' pid {} failed: {}", state.spec->name, state.running_pid,
                   std::strerror(errno));
      } else if (WIFEXITED(status)) {
        run.exit_code = WEXITSTATUS(status);
      } else if (WIFSIGNALED(status)) {
        run.signal = WTERMSIG(status);
      } else {
        continue;  // stopped/continued notifications are not exits
      }
      run.stopped_by_launcher = state.term_sent;
      run.killed_after_timeout = state.kill_sent;
      state.running_pid = 0;
      state.kill_deadline.reset();
      on_exit(state, run, now);
    }
  }

  void on_exit(ProcessState& state, const RunRecord& run, Clock::time_point now) {
    log_.info("'{}' pid {} {}{}", state.spec->name, run.pid, describe_exit(run),
              run.stopped_by_launcher ? " (stopped by launcher)" : "");
    if (state.spec->role == ProcessRole::Arm) {
      on_arm_exit(state, run);
      return;
    }
    if (shutting_down_) return;  // exits during shutdown are the shutdown's doing, not failures
    const bool clean = run.exit_code && *run.exit_code == 0;
    if (!clean && state.spec->respawn && state.respawns_used < state.spec->respawn_max) {
      state.respawn_at = now + kRespawnBackoff;
      log_.info("respawning '{}' in {} ms (respawn {} of {})", state.spec->name, kRespawnBackoff.count(),
                state.respawns_used + 1, state.spec->respawn_max);
      return;
    }
    if (!clean) fail(state, describe_exit(run));
    if (state.spec->required)
      begin_shutdown("required process '" + state.spec->name + "' " + describe_exit(run));
  }

  // The arm process's end is the arming's outcome: one line that says it, and never a reason to
  // stop the others (a stack that did not arm is still worth inspecting). A failed arm still
  // counts as a failure of the launch: the flight it asked for did not happen.
  void on_arm_exit(ProcessState& state, const RunRecord& run) {
    if (run.exit_code && *run.exit_code == 0) {
      log_.info("arm: vehicle armed");
      return;
    }
    if (shutting_down_ || run.stopped_by_launcher) {
      log_.info("arm: stopped before the vehicle was armed (see {})", state.outcome.log_path);
      return;
    }
    state.outcome.failed = true;
    state.outcome.failure = describe_exit(run);
    const std::string line = "arm: failed (see " + state.outcome.log_path + ")";
    failures_.push_back(line);
    log_.error("{}", line);
  }

  void respawn_due(Clock::time_point now) {
    if (shutting_down_) return;
    for (auto& state : states_) {
      if (state.respawn_at && now >= *state.respawn_at) {
        state.respawn_at.reset();
        ++state.respawns_used;
        start(state);
        if (shutting_down_) return;
      }
    }
  }

  spdlog::logger& log_;
  std::string run_dir_;
  std::vector<ProcessState> states_;
  std::vector<std::string> failures_;
  bool shutting_down_ = false;
  std::string stop_reason_;
  std::size_t stop_cursor_ = 0;
};

}  // namespace

void block_supervisor_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGCHLD);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigprocmask(SIG_BLOCK, &set, nullptr);
  // A closed stdout (e.g. piped into head) must not kill the launcher while children run.
  ::signal(SIGPIPE, SIG_IGN);
}

SupervisorResult supervise(const std::vector<ResolvedProcess>& processes, const std::string& run_dir,
                           spdlog::logger& log) {
  Supervisor supervisor(processes, run_dir, log);
  return supervisor.run();
}

}  // namespace pf::launch
