#include "realtime_stack.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "dds/topics.hpp"

extern char** environ;

namespace pf::test::rt {
namespace {

using namespace std::chrono_literals;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The children spawned here and not yet reaped, so that a SIGTERM or SIGINT to the test (a ctest
// timeout, a Ctrl-C) passes on to them, by PID, before the test dies: otherwise a stack, or a
// launcher holding network namespaces, would outlive it. Slots, not a container: the handler reads
// them, and may only do what is async-signal-safe.
constexpr std::size_t kChildSlots = 64;
std::array<std::atomic<pid_t>, kChildSlots> g_children{};

extern "C" void pass_stop_to_children(int sig) {
  for (auto& slot : g_children) {
    const pid_t pid = slot.load();
    if (pid > 0) ::kill(pid, SIGTERM);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void install_stop_forwarding() {
  static const bool installed = [] {
    for (const int sig : {SIGTERM, SIGINT}) {
      struct sigaction old {};
      // Leaves alone a handler somebody else installed.
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_DFL) {
        struct sigaction forward {};
        forward.sa_handler = pass_stop_to_children;
        ::sigemptyset(&forward.sa_mask);
        ::sigaction(sig, &forward, nullptr);
      }
    }
    return true;
  }();
  (void)installed;
}

void remember_child(pid_t pid) {
  install_stop_forwarding();
  for (auto& slot : g_children) {
    pid_t empty = 0;
    if (slot.compare_exchange_strong(empty, pid)) return;
  }
  // All slots taken: this child is still killed by its owner, just not passed a stop signal.
}

void forget_child(pid_t pid) {
  for (auto& slot : g_children) {
    pid_t expected = pid;
    if (slot.compare_exchange_strong(expected, 0)) return;
  }
}

// waitpid that forgets a reaped child.
pid_t reap(pid_t pid, int* status, int flags) {
  const pid_t r = ::waitpid(pid, status, flags);
  if (r == pid || (r < 0 && errno == ECHILD)) forget_child(pid);
  return r;
}

// posix_spawn with stdin from /dev/null and stdout/stderr into the given files (the same file for
// both when they are equal).
pid_t spawn_with_files(const std::vector<std::string>& args, const std::filesystem::path& out,
                       const std::filesystem::path& err) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (err == out) {
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  } else {
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  // Nothing else: not the test's DDS sockets (a child holding them keeps the test's ports alive
  // after the test, and receives on them), nor another child's pipes.
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) errno = rc;  // posix_spawn reports its error instead of setting errno
  if (rc == 0) remember_child(pid);
  return rc == 0 ? pid : -1;
}

}  // namespace

double percentile95(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

uint64_t wall_ns() {
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<uint64_t>(now.tv_sec) * 1'000'000'000ull + static_cast<uint64_t>(now.tv_nsec);
}

// ---------------------------------------------------------------------------------------------
// Process

Process::~Process() {
  if (pid_ > 0 && !status_) {
    ::kill(pid_, SIGKILL);
    int st = 0;
    reap(pid_, &st, 0);
  }
}

bool Process::spawn(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  log_ = log;
  status_.reset();
  pid_ = spawn_with_files(argv, log, log);
  return pid_ > 0;
}

bool Process::running() {
  if (pid_ <= 0 || status_) return false;
  int st = 0;
  const pid_t r = reap(pid_, &st, WNOHANG);
  if (r == 0) return true;
  if (r == pid_) status_ = st;
  return false;
}

bool Process::signal(int sig) const { return pid_ > 0 && !status_ && ::kill(pid_, sig) == 0; }

std::optional<int> Process::wait(Seconds timeout) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (running()) {
    if (Clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(10ms);
  }
  return status_;
}

std::string describe_status(int st) {
  if (WIFEXITED(st)) return "exit " + std::to_string(WEXITSTATUS(st));
  if (WIFSIGNALED(st)) return "signal " + std::to_string(WTERMSIG(st)) + " (" + strsignal(WTERMSIG(st)) + ")";
  return "status " + std::to_string(st);
}

bool exited_zero(const std::optional<int>& st) { return st && WIFEXITED(*st) && WEXITSTATUS(*st) == 0; }

int run_program(const std::vector<std::string>& argv, const std::filesystem::path& out_file,
                const std::filesystem::path& err_file, Seconds timeout) {
  const pid_t pid = spawn_with_files(argv, out_file, err_file);
  if (pid <= 0) return -1;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  int st = 0;
  for (;;) {
    const pid_t r = reap(pid, &st, WNOHANG);
    if (r == pid) break;
    if (r < 0) {
      forget_child(pid);
      return -1;
    }
    if (Clock::now() >= end) {
      ::kill(pid, SIGKILL);
      reap(pid, &st, 0);
      return -1;
    }
    std::this_thread::sleep_for(10ms);
  }
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  return WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
}

const char* name(Service s) {
  switch (s) {
    case Service::Plant:
      return "plant";
    case Service::Controller:
      return "controller";
    case Service::Mocap:
      return "mocap";
    case Service::Setpoint:
      return "setpoint";
    case Service::Logger:
      return "logger";
    case Service::Joystick:
      return "joystick";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// RealtimeStack

RealtimeStack::RealtimeStack(StackOptions options) : options_(std::move(options)) {
  std::filesystem::create_directories(options_.dir);
  for (Service s : options_.services) processes_[s] = std::make_unique<Process>();
}

RealtimeStack::~RealtimeStack() = default;

std::vector<std::string> RealtimeStack::argv(Service s, int start) {
  const std::string domain = std::to_string(options_.domain);
  auto exe = [&](const char* program) { return (options_.bin_dir / program).string(); };
  switch (s) {
    case Service::Plant: {
      std::ostringstream duration;
      duration << options_.plant_duration_s;
      std::vector<std::string> a = {exe("pf-plant"), "--clock",      "realtime", "--profile", "lab",
                                    "--duration",    duration.str(), "--domain", domain};
      if (!options_.plant_config.empty()) a.insert(a.end(), {"--config", options_.plant_config});
      return a;
    }
    case Service::Controller: {
      std::vector<std::string> a = {exe("pf-controller"), "--clock", "realtime", "--profile", "lab",
                                    "--domain",           domain};
      if (!options_.controller_config.empty()) a.insert(a.end(), {"--config", options_.controller_config});
      return a;
    }
    case Service::Mocap: {
      std::vector<std::string> a = {exe("pf-mocap"), "--clock",  "realtime", "--profile",
                                    "lab",           "--domain", domain};
      if (!options_.mocap_config.empty()) a.insert(a.end(), {"--config", options_.mocap_config});
      return a;
    }
    case Service::Setpoint: {
      std::vector<std::string> a = {exe("pf-setpoint"), "--clock",  "realtime", "--mission",
                                    options_.mission,   "--domain", domain};
      if (!options_.setpoint_config.empty()) a.insert(a.end(), {"--config", options_.setpoint_config});
      return a;
    }
    case Service::Joystick: {
      std::vector<std::string> a = {exe("pf-joystick"), "--domain", domain};
      a.insert(a.end(), options_.joystick_args.begin(), options_.joystick_args.end());
      return a;
    }
    case Service::Logger: {
      const auto mcap = options_.dir / ("recording-" + std::to_string(start) + ".mcap");
      recordings_.push_back(mcap);
      return {exe("pf-logger"),
              "--clock",
              "realtime",
              "--format",
              "both",
              "--out",
              (options_.dir / ("logger-" + std::to_string(start))).string(),
              "--mcap",
              mcap.string(),
              "--domain",
              domain};
    }
  }
  return {};
}

bool RealtimeStack::start(Service s, std::string* error) {
  Process& p = *processes_.at(s);
  if (p.running()) {
    if (error) *error = std::string(name(s)) + " is still running";
    return false;
  }
  const int n = ++starts_[s];
  const auto log = options_.dir / (std::string(name(s)) + "-" + std::to_string(n) + ".log");
  if (!p.spawn(argv(s, n), log)) {
    if (error) *error = std::string("could not spawn ") + name(s) + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

bool RealtimeStack::start_all(std::string* error) {
  // The plant first: the other services then see its writers as soon as they exist.
  for (Service s : options_.services) {
    if (!start(s, error)) return false;
  }
  return true;
}

std::vector<std::string> RealtimeStack::dead(std::optional<Service> except) {
  std::vector<std::string> out;
  for (Service s : options_.services) {
    if (except && *except == s) continue;
    Process& p = *processes_.at(s);
    if (!p.running()) {
      out.push_back(std::string(name(s)) + " (pid " + std::to_string(p.pid()) + ", " +
                    (p.status() ? describe_status(*p.status()) : "never started") + ", log " +
                    p.log().string() + ")");
    }
  }
  return out;
}

int RealtimeStack::arm(double wait_ready_s, std::string* output) {
  const int n = ++arms_;
  const auto out = options_.dir / ("arm-" + std::to_string(n) + ".out");
  const auto err = options_.dir / ("arm-" + std::to_string(n) + ".err");
  std::ostringstream wait;
  wait << wait_ready_s;
  const int rc =
      run_program({(options_.bin_dir / "pf-vehicle-ctl").string(), "arm", "--wait-ready", wait.str(),
                   "--domain", std::to_string(options_.domain), "--sender", "pf-fault-test"},
                  out, err, Seconds(wait_ready_s + 30.0));
  if (output) *output = read_text(out) + read_text(err);
  return rc;
}

std::map<Service, int> RealtimeStack::stop_all(Seconds timeout) {
  for (Service s : options_.services) {
    if (processes_.at(s)->running()) processes_.at(s)->signal(SIGTERM);
  }
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  std::map<Service, int> out;
  for (Service s : options_.services) {
    Process& p = *processes_.at(s);
    const auto left = std::max(Seconds(0.0), std::chrono::duration_cast<Seconds>(end - Clock::now()));
    auto st = p.wait(left);
    if (!st && p.pid() > 0) {
      p.signal(SIGKILL);
      st = p.wait(Seconds(10.0));
    }
    if (st) out[s] = *st;
  }
  return out;
}

int RealtimeStack::bag_info(const std::filesystem::path& file, std::string* json_out, std::string* err_out) {
  const int n = ++infos_;
  const auto out = options_.dir / ("bag-info-" + std::to_string(n) + ".json");
  const auto err = options_.dir / ("bag-info-" + std::to_string(n) + ".err");
  const int rc = run_program({(options_.bin_dir / "pf-bag").string(), "info", file.string(), "--json"}, out,
                             err, Seconds(60.0));
  if (json_out) *json_out = read_text(out);
  if (err_out) *err_out = read_text(err);
  return rc;
}

std::string RealtimeStack::log_text(Service s) { return read_text(processes_.at(s)->log()); }

// ---------------------------------------------------------------------------------------------
// Observer

double tilt_deg(const std::array<double, 4>& q) {
  const double x = q[1], y = q[2];
  return std::acos(std::clamp(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0)) * 180.0 / M_PI;
}

Observer::Observer(int domain)
    : participant_(
          std::make_unique<pf::dds::Participant>(static_cast<uint32_t>(domain), "pf-fault-observer")) {
  using pf::dds::QosSet;
  auto& p = *participant_;
  p.make_reader<pf::msg::SimTruthPubSubType>(
      pf::dds::kSimTruth, [this](const pf::msg::SimTruth& t) { on_truth(t); }, QosSet::Realtime);
  p.make_reader<pf::msg::VehicleStatusPubSubType>(
      pf::dds::kVehicleStatus,
      [this](const pf::msg::VehicleStatus& v) {
        const auto now = Clock::now();
        std::lock_guard lock(mutex_);
        snap_.vehicle = v;
        ++snap_.vehicle_statuses;
        if (v.arming() != pf::msg::ARMING_ARMED) snap_.watch.disarmed_seen = true;
        fire(vehicle_probes_, v, v.reason().to_string(), now);
        changed();
      },
      QosSet::Realtime);
  p.make_reader<pf::msg::ControllerStatusPubSubType>(
      pf::dds::kControllerStatus,
      [this](const pf::msg::ControllerStatus& c) {
        const auto now = Clock::now();
        std::lock_guard lock(mutex_);
        snap_.controller = c;
        ++snap_.controller_statuses;
        if (c.mode() == pf::msg::MODE_FAILSAFE) {
          ++snap_.failsafe_statuses;
          if (!snap_.watch.failsafe_seen) snap_.watch.first_failsafe_reason = c.mode_reason().to_string();
          snap_.watch.failsafe_seen = true;
        }
        fire(controller_probes_, c, "mode " + std::to_string(c.mode()) + ": " + c.mode_reason().to_string(),
             now);
        changed();
      },
      QosSet::Realtime);
  p.make_reader<pf::msg::SetpointPubSubType>(
      pf::dds::kSetpoint,
      [this](const pf::msg::Setpoint& s) {
        const auto now = Clock::now();
        std::lock_guard lock(mutex_);
        if (!snap_.setpoint || snap_.setpoint->position() != s.position()) snap_.setpoint_changed_at = now;
        snap_.setpoint = s;
        ++snap_.setpoints;
        snap_.last_setpoint_at = now;
        fire(setpoint_probes_, s, "seq " + std::to_string(s.seq()), now);
        changed();
      },
      QosSet::Realtime);
  p.make_reader<pf::msg::MocapPosePubSubType>(
      pf::dds::kMocapPose,
      [this](const pf::msg::MocapPose& m) {
        const auto now = Clock::now();
        std::lock_guard lock(mutex_);
        ++snap_.poses;
        snap_.last_pose_at = now;
        fire(pose_probes_, m, "frame " + std::to_string(m.frame_number()), now);
        changed();
      },
      QosSet::Realtime);
  p.make_reader<pf::msg::ActuatorCommandPubSubType>(
      pf::dds::kCommand,
      [this](const pf::msg::ActuatorCommand& c) {
        const auto now = Clock::now();
        std::lock_guard lock(mutex_);
        ++snap_.commands;
        snap_.command = c;
        snap_.last_command_at = now;
        fire(command_probes_, c, "seq " + std::to_string(c.seq()), now);
        changed();
      },
      QosSet::Realtime);
  p.make_reader<pf::msg::NodeHealthPubSubType>(
      pf::dds::kHealth,
      [this](const pf::msg::NodeHealth& h) {
        const auto now = Clock::now();
        std::lock_guard lock(mutex_);
        snap_.health[h.node().to_string()] = h;
        fire(health_probes_, h,
             h.node().to_string() + " pid " + std::to_string(h.pid()) + ": " + h.detail().to_string(), now);
        changed();
      },
      QosSet::Realtime);
}

Observer::~Observer() { participant_->close(); }

void Observer::changed() {
  ++version_;
  cv_.notify_all();
}

void Observer::on_truth(const pf::msg::SimTruth& t) {
  const auto now = Clock::now();
  std::lock_guard lock(mutex_);
  snap_.truth = t;
  ++snap_.truths;
  snap_.watch.max_descent_mps = std::max(snap_.watch.max_descent_mps, -t.velocity()[2]);
  snap_.watch.max_tilt_deg = std::max(snap_.watch.max_tilt_deg, tilt_deg(t.orientation()));
  if (snap_.setpoint && snap_.setpoint_changed_at && now >= *snap_.setpoint_changed_at + settle_) {
    const auto& p = t.position();
    const auto& r = snap_.setpoint->position();
    const double d = std::sqrt((p[0] - r[0]) * (p[0] - r[0]) + (p[1] - r[1]) * (p[1] - r[1]) +
                               (p[2] - r[2]) * (p[2] - r[2]));
    snap_.watch.max_distance_m = std::max(snap_.watch.max_distance_m, d);
    ++snap_.watch.distance_samples;
    snap_.watch.distances_m.push_back(d);
  }
  fire(truth_probes_, t, "z " + std::to_string(t.position()[2]) + ", thrust " + std::to_string(t.thrust()),
       now);
  changed();
}

template <class T>
std::shared_ptr<const Trigger> Observer::add(Probes<T>& probes, std::function<bool(const T&)> p) {
  auto t = std::make_shared<Trigger>();
  std::lock_guard lock(mutex_);
  probes.list.emplace_back(std::move(p), t);
  return t;
}

template <class T>
void Observer::fire(Probes<T>& probes, const T& sample, const std::string& what, Clock::time_point now) {
  // Fired probes leave the list: a benchmark adds a few per repetition, and a long list would
  // cost every 500 Hz truth sample.
  auto& list = probes.list;
  list.erase(std::remove_if(list.begin(), list.end(),
                            [&](auto& entry) {
                              if (entry.second.use_count() == 1) return true;  // nobody waits for it
                              if (!entry.first(sample)) return false;
                              entry.second->fired_at = now;
                              entry.second->what = what;
                              return true;
                            }),
             list.end());
}

std::shared_ptr<const Trigger> Observer::probe_truth(TruthProbe p) {
  return add(truth_probes_, std::move(p));
}
std::shared_ptr<const Trigger> Observer::probe_vehicle(VehicleProbe p) {
  return add(vehicle_probes_, std::move(p));
}
std::shared_ptr<const Trigger> Observer::probe_controller(ControllerProbe p) {
  return add(controller_probes_, std::move(p));
}
std::shared_ptr<const Trigger> Observer::probe_setpoint(SetpointProbe p) {
  return add(setpoint_probes_, std::move(p));
}
std::shared_ptr<const Trigger> Observer::probe_pose(PoseProbe p) { return add(pose_probes_, std::move(p)); }
std::shared_ptr<const Trigger> Observer::probe_command(CommandProbe p) {
  return add(command_probes_, std::move(p));
}
std::shared_ptr<const Trigger> Observer::probe_health(HealthProbe p) {
  return add(health_probes_, std::move(p));
}

Trigger Observer::read(const std::shared_ptr<const Trigger>& t) const {
  std::lock_guard lock(mutex_);
  return *t;
}

Snapshot Observer::snapshot() const {
  std::lock_guard lock(mutex_);
  return snap_;
}

bool Observer::wait_for(const std::function<bool(const Snapshot&)>& done, Seconds timeout,
                        const std::function<bool()>& keep_going) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      if (done(snap_)) return true;
      const uint64_t seen = version_;
      cv_.wait_for(lock, 20ms, [&] { return version_ != seen; });
      if (done(snap_)) return true;
    }
    // Outside the lock: the caller's check may reap children, which takes time.
    if (keep_going && !keep_going()) return false;
    if (Clock::now() >= end) return false;
  }
}

bool Observer::wait_fired(const std::shared_ptr<const Trigger>& trigger, Seconds timeout,
                          const std::function<bool()>& keep_going) {
  // Triggers change only under the lock that wait_for holds while it asks.
  return wait_for([&trigger](const Snapshot&) { return trigger->fired_at.has_value(); }, timeout, keep_going);
}

void Observer::reset_watch(Seconds settle) {
  std::lock_guard lock(mutex_);
  snap_.watch = Watch{};
  settle_ = std::chrono::duration_cast<Clock::duration>(settle);
}

}  // namespace pf::test::rt
