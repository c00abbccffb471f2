#pragma once
// The five realtime services as separate processes this harness starts itself (posix_spawn, one log
// file per start, signalled by PID only), and a DDS observer of what they publish. Shared by the
// realtime fault tests and the detection-time benchmark (tools/bench_faults), so it uses neither
// gtest nor the test file helpers: paths come in through StackOptions.
#include <sys/types.h>

#include <array>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dds/participant.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::test::rt {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// CLOCK_REALTIME now [ns]: the clock of MCAP log times and of health stamps.
uint64_t wall_ns();

// The 95th percentile (nearest rank below) of `values`, 0 for none: the tests' tracking measure,
// which lets a moment's sag from a loaded host's scheduling pass while a real fault does not.
double percentile95(std::vector<double> values);

// One child process. Only ever signalled through its own PID, never a group or a name.
class Process {
 public:
  Process() = default;
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process();  // SIGKILLs and reaps a child still running, so a failed test leaves nothing behind

  // posix_spawn of argv[0] with stdout and stderr into `log` (truncated). False if it failed.
  bool spawn(const std::vector<std::string>& argv, const std::filesystem::path& log);
  pid_t pid() const { return pid_; }
  // waitpid(pid, WNOHANG) == 0; reaps (and remembers the status of) a child that has exited.
  bool running();
  bool signal(int sig) const;
  // Waits up to `timeout` for the child to exit; its wait status, or nullopt if still running.
  std::optional<int> wait(Seconds timeout);
  // Wait status of the exited child, nullopt while it runs or before spawn.
  std::optional<int> status() const { return status_; }
  const std::filesystem::path& log() const { return log_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::filesystem::path log_;
};

// Text of a wait status: "exit 0", "signal 9 (Killed)".
std::string describe_status(int wait_status);
bool exited_zero(const std::optional<int>& wait_status);

// Runs a short-lived program to completion (argv[0] is a path) with stdout into `out_file` and
// stderr into `err_file`; its exit code, 128 + signal, or -1 if it could not be started or did
// not finish within `timeout` (then it is killed by PID).
int run_program(const std::vector<std::string>& argv, const std::filesystem::path& out_file,
                const std::filesystem::path& err_file, Seconds timeout);

enum class Service { Plant, Controller, Mocap, Setpoint, Logger, Joystick };
inline constexpr std::array<Service, 5> kServices = {Service::Plant, Service::Controller, Service::Mocap,
                                                     Service::Setpoint, Service::Logger};
const char* name(Service s);  // "plant", "controller", ...

struct StackOptions {
  std::filesystem::path dir;      // logs, recordings and pf-vehicle-ctl output go here
  std::filesystem::path bin_dir;  // build/bin
  int domain = 0;
  std::string mission = "hover";
  std::string plant_config;       // --config for pf-plant; empty: its defaults
  std::string controller_config;  // --config for pf-controller; empty: its defaults
  // pf-plant --duration: 0 runs until stopped. A bound keeps the 500 Hz plant from running on
  // forever if this process is killed (a ctest timeout) before it could stop its children.
  double plant_duration_s = 0.0;
  // What start_all starts (in this order), stops and reports on: the five by default.
  std::vector<Service> services{kServices.begin(), kServices.end()};
  std::vector<std::string> joystick_args;  // pf-joystick: e.g. --device FIFO --config FILE
  std::string setpoint_config;             // --config for pf-setpoint; empty: its defaults
  std::string mocap_config;                // --config for pf-mocap; empty: its defaults (type sim)
};

// The realtime stack: pf-plant --clock realtime, pf-controller --profile lab, pf-mocap, pf-setpoint
// --mission M, pf-logger --format both. Each start of a service gets its own log
// (DIR/NAME-N.log); each start of the logger its own recording (DIR/recording-N.mcap, DIR/logger-N/).
class RealtimeStack {
 public:
  explicit RealtimeStack(StackOptions options);
  ~RealtimeStack();  // whatever still runs is killed by PID (Process::~Process)

  // Starts every service; false (with `error` set) if one could not be spawned.
  bool start_all(std::string* error = nullptr);
  // (Re)starts one service; the previous instance must have exited.
  bool start(Service s, std::string* error = nullptr);
  Process& process(Service s) { return *processes_.at(s); }
  int starts(Service s) const { return starts_.count(s) ? starts_.at(s) : 0; }

  // The services not running right now, other than `except`, with how each ended.
  std::vector<std::string> dead(std::optional<Service> except = std::nullopt);

  // pf-vehicle-ctl arm --wait-ready S: its exit code; stdout and stderr in DIR/arm-N.{out,err}.
  int arm(double wait_ready_s, std::string* output = nullptr);

  // SIGTERM to every running service (by PID), then waits up to `timeout` for each; the ones still
  // running after that are SIGKILLed. Wait status per service of the instance that ran last.
  std::map<Service, int> stop_all(Seconds timeout);

  // Every recording the loggers were given, in start order.
  const std::vector<std::filesystem::path>& recordings() const { return recordings_; }
  // pf-bag info --json FILE: exit code; stdout in `json_out`, stderr in `err_out` (if given).
  int bag_info(const std::filesystem::path& file, std::string* json_out, std::string* err_out = nullptr);

  const StackOptions& options() const { return options_; }
  std::string log_text(Service s);  // log of the current instance

 private:
  std::vector<std::string> argv(Service s, int start);

  StackOptions options_;
  std::map<Service, std::unique_ptr<Process>> processes_;
  std::map<Service, int> starts_;
  std::vector<std::filesystem::path> recordings_;
  int arms_ = 0, infos_ = 0;
};

// Tilt of body z from world z [deg], from a (w, x, y, z) quaternion.
double tilt_deg(const std::array<double, 4>& q);

// Extremes over the truth and statuses since reset_watch().
struct Watch {
  double max_descent_mps = 0.0;  // largest -v_z
  double max_tilt_deg = 0.0;
  // Distance of the truth from the latest set-point, over the samples that arrived once that
  // set-point had been in force for the settle time given to reset_watch (a new corner of the
  // square is a step the vehicle needs time for, not a tracking error).
  double max_distance_m = 0.0;
  uint64_t distance_samples = 0;
  std::vector<double> distances_m;  // each of those samples' distance, in arrival order
  bool failsafe_seen = false;       // a controller status with MODE_FAILSAFE
  bool disarmed_seen = false;       // a vehicle status not armed
  std::string first_failsafe_reason;
};

// What the observer has heard so far. Times are arrival times on the steady clock.
struct Snapshot {
  std::optional<pf::msg::SimTruth> truth;
  std::optional<pf::msg::VehicleStatus> vehicle;
  std::optional<pf::msg::ControllerStatus> controller;
  std::optional<pf::msg::Setpoint> setpoint;
  uint64_t truths = 0, vehicle_statuses = 0, controller_statuses = 0, setpoints = 0, poses = 0, commands = 0;
  std::optional<Clock::time_point> last_pose_at, last_command_at, last_setpoint_at;
  std::optional<pf::msg::ActuatorCommand> command;
  std::map<std::string, pf::msg::NodeHealth> health;     // latest per node
  uint64_t failsafe_statuses = 0;                        // controller statuses in MODE_FAILSAFE
  std::optional<Clock::time_point> setpoint_changed_at;  // a set-point with a new position arrived
  Watch watch;                                           // since the last reset_watch()
};

// A one-shot probe: the arrival time of the first sample satisfying a predicate.
struct Trigger {
  std::optional<Clock::time_point> fired_at;
  std::string what;  // a description of that sample, e.g. its reason text
};

// Reads pf/sim/truth, pf/vehicle/status, pf/controller/status, pf/setpoint, pf/mocap/pose,
// pf/vehicle/command and pf/health with the realtime QoS family (through pf::dds::Participant, so
// the loopback-only profile holds) and keeps the latest of each.
class Observer {
 public:
  explicit Observer(int domain);
  ~Observer();

  Snapshot snapshot() const;
  // Waits until `done(snapshot)` holds, re-checking on every sample and at least every 20 ms. Stops
  // early (false) once `keep_going()` (if given) is false, or after `timeout`. `done` runs under the
  // observer's lock: it must not call back into the observer.
  bool wait_for(const std::function<bool(const Snapshot&)>& done, Seconds timeout,
                const std::function<bool()>& keep_going = {});
  // Waits (like wait_for) until the trigger has fired.
  bool wait_fired(const std::shared_ptr<const Trigger>& trigger, Seconds timeout,
                  const std::function<bool()>& keep_going = {});

  // Starts a new Watch; distances count from `settle` after each change of the set-point.
  void reset_watch(Seconds settle = Seconds(3.0));
  Watch watch() const { return snapshot().watch; }

  // One-shot probes, evaluated in the DDS callback on each sample as it arrives.
  using TruthProbe = std::function<bool(const pf::msg::SimTruth&)>;
  using VehicleProbe = std::function<bool(const pf::msg::VehicleStatus&)>;
  using ControllerProbe = std::function<bool(const pf::msg::ControllerStatus&)>;
  using SetpointProbe = std::function<bool(const pf::msg::Setpoint&)>;
  using PoseProbe = std::function<bool(const pf::msg::MocapPose&)>;
  using CommandProbe = std::function<bool(const pf::msg::ActuatorCommand&)>;
  using HealthProbe = std::function<bool(const pf::msg::NodeHealth&)>;
  std::shared_ptr<const Trigger> probe_truth(TruthProbe p);
  std::shared_ptr<const Trigger> probe_vehicle(VehicleProbe p);
  std::shared_ptr<const Trigger> probe_controller(ControllerProbe p);
  std::shared_ptr<const Trigger> probe_setpoint(SetpointProbe p);
  std::shared_ptr<const Trigger> probe_pose(PoseProbe p);
  std::shared_ptr<const Trigger> probe_command(CommandProbe p);
  std::shared_ptr<const Trigger> probe_health(HealthProbe p);
  // Reads a trigger under the observer's lock.
  Trigger read(const std::shared_ptr<const Trigger>& t) const;

 private:
  template <class T>
  struct Probes {
    std::vector<std::pair<std::function<bool(const T&)>, std::shared_ptr<Trigger>>> list;
  };
  template <class T>
  std::shared_ptr<const Trigger> add(Probes<T>& probes, std::function<bool(const T&)> p);
  template <class T>
  void fire(Probes<T>& probes, const T& sample, const std::string& what, Clock::time_point now);
  void on_truth(const pf::msg::SimTruth& t);
  void changed();

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  uint64_t version_ = 0;
  Snapshot snap_;
  Clock::duration settle_{};
  Probes<pf::msg::SimTruth> truth_probes_;
  Probes<pf::msg::VehicleStatus> vehicle_probes_;
  Probes<pf::msg::ControllerStatus> controller_probes_;
  Probes<pf::msg::Setpoint> setpoint_probes_;
  Probes<pf::msg::MocapPose> pose_probes_;
  Probes<pf::msg::ActuatorCommand> command_probes_;
  Probes<pf::msg::NodeHealth> health_probes_;
  // Last: its destructor (close) stops the callbacks before the state above goes away.
  std::unique_ptr<pf::dds::Participant> participant_;
};

}  // namespace pf::test::rt
