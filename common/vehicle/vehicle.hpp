#pragma once
// The vehicle seam: every backend (the simulator, a PX4 bridge) is a subclass of Vehicle. The
// checks a real drone needs live here, in the base, once: a command reaches a backend's apply()
// only through submit(), which refuses what is not finite, what arrives while disarmed or killed,
// and what is stale, and clamps to the vehicle's limits. The base also owns the arming state
// (ARM, DISARM, KILL) and the staleness timer that cuts the motors when commands stop.
//
// Time: every call takes `now_ns` on the vehicle's own clock (simulated time in lockstep, the
// vehicle's step clock in realtime). Commands carry the stamp of the state sample they answer,
// stamped on that same clock, so their age is measured end to end. No clock is read in here,
// which keeps lockstep runs deterministic and the tests exact.
#include <Eigen/Core>
#include <cstdint>
#include <mutex>
#include <string>

namespace pf::vehicle {

enum class Arming : uint8_t { Disarmed = 0, Armed = 1, Killed = 2 };   // IDL ARMING_*
enum class ControlAction : uint8_t { Arm = 0, Disarm = 1, Kill = 2 };  // IDL CONTROL_*

const char* to_string(Arming arming);
const char* to_string(ControlAction action);

struct Command {
  uint64_t state_stamp_ns = 0;  // vehicle-clock stamp of the state sample this command answers
  double thrust = 0.0;          // along body z [N]
  Eigen::Vector3d torque_body = Eigen::Vector3d::Zero();  // [N m]
  bool controller_ready = false;                          // the controller's inputs are all fresh
};

// What a backend is asked to produce: already checked and within limits.
struct ActuatorSetpoint {
  double thrust = 0.0;
  Eigen::Vector3d torque_body = Eigen::Vector3d::Zero();
};

struct SafetyConfig {
  double command_timeout_s = 0.05;  // an accepted command older than this: motors cut
  // Armed with the motors on and the last accepted command older than this: `commands_late` in
  // the status, at once, while the cut still waits for command_timeout_s. Detection within a few
  // command periods without cutting on every scheduling hiccup of a loaded host. 0: off.
  double command_late_s = 0.0;
  double disarm_after_stale_s = 0.5;  // stale this long: disarmed, a new ARM is needed
  bool limits_enabled = false;        // clamp to the envelope below (off: the paper's unlimited plant)
  double min_thrust_n = 0.0;
  double max_thrust_n = 10.0;
  double max_torque_nm = 1.0;  // per body axis
};

enum class Verdict : uint8_t { Applied, Clamped, NotFinite, NotArmed, Killed, Stale };
const char* to_string(Verdict verdict);
inline bool accepted(Verdict v) { return v == Verdict::Applied || v == Verdict::Clamped; }

struct ControlResult {
  bool accepted = false;
  std::string reason;  // why it was refused, or what changed
};

struct VehicleStatus {
  Arming arming = Arming::Disarmed;
  bool motors_on = false;      // an accepted, fresh command is being applied
  bool command_fresh = false;  // the last command seen (accepted or not) is within the timeout
  bool commands_late = false;  // motors on, the last accepted command older than command_late_s
  bool armable = false;
  uint64_t commands_accepted = 0;
  uint64_t commands_refused = 0;
  uint64_t commands_clamped = 0;
  uint64_t deadline_misses = 0;
  uint64_t stale_cuts = 0;
  std::string last_control_sender;
  std::string reason;       // the latest refusal, cut or state change
  std::string not_armable;  // while not armed: why an ARM now would be refused ("" if it would not)
  uint64_t version = 0;     // grows on every change of arming, motors_on, commands_late or reason
};

class Vehicle {
 public:
  explicit Vehicle(const SafetyConfig& config);
  virtual ~Vehicle() = default;
  Vehicle(const Vehicle&) = delete;
  Vehicle& operator=(const Vehicle&) = delete;

  // The one door for commands. Refused commands never reach apply(); a refused command that is
  // finite and fresh still counts as "seen", so the arming check can judge the controller.
  Verdict submit(const Command& command, uint64_t now_ns);
  // ARM: refused (with the reason) unless the last command seen is fresh and says the controller
  // is ready, and not while killed. DISARM: motors off, clears a KILL. KILL: motors off at once,
  // latched until DISARM then ARM. `sender` is kept for the status and the logs.
  ControlResult control(ControlAction action, const std::string& sender, uint64_t now_ns);
  // The staleness timer: call on every vehicle step. Cuts the motors once the last accepted
  // command is older than command_timeout_s; disarms after disarm_after_stale_s.
  void tick(uint64_t now_ns);
  // A realtime command deadline passed (DDS): counted, and the staleness check runs at once.
  void deadline_missed(uint64_t now_ns);

  VehicleStatus status(uint64_t now_ns) const;
  // The same into `out`, whose strings keep their capacity: a loop that reads the status every
  // step allocates nothing once its buffer has held the longest reason.
  void fill_status(VehicleStatus& out, uint64_t now_ns) const;
  bool armable(uint64_t now_ns, std::string* why) const;
  Arming arming() const;
  const SafetyConfig& safety() const { return config_; }

 protected:
  // A backend produces this setpoint until the next apply() or cut_motors(). Called with the
  // base's lock held: do not call back into the base.
  virtual void apply(const ActuatorSetpoint& setpoint) = 0;
  // Zero thrust and torque now (stale commands, DISARM, KILL).
  virtual void cut_motors() = 0;
  // Told after every arming change, e.g. for a bridge that must forward it; lock held.
  virtual void on_arming_changed(Arming /*arming*/, const std::string& /*reason*/) {}
  // The backend's own condition for an ARM (e.g. a bridge: the autopilot is heard and its
  // pre-flight checks pass), judged before the base's own; lock held.
  virtual bool backend_armable(uint64_t /*now_ns*/, std::string* /*why*/) const { return true; }

 private:
  bool armable_locked(uint64_t now_ns, std::string* why) const;
  void set_arming_locked(Arming arming, const std::string& reason);
  // `kind` groups reasons that differ only in numbers (ages): one log line and one status change per kind.
  void set_reason_locked(const std::string& reason, const std::string& kind = "");
  void cut_locked(const std::string& reason);
  void staleness_locked(uint64_t now_ns);
  void set_late_locked(bool late);
  double age_s(uint64_t since_ns, uint64_t now_ns) const;

  SafetyConfig config_;
  uint64_t timeout_ns_;
  uint64_t disarm_ns_;
  uint64_t late_ns_;
  mutable std::mutex mutex_;  // DDS threads (commands, controls, deadlines) and the vehicle loop
  VehicleStatus status_;
  bool have_seen_ = false;
  uint64_t last_seen_stamp_ns_ = 0;  // state stamp of the last finite command seen
  bool last_seen_ready_ = false;
  bool have_accepted_ = false;
  uint64_t last_accepted_ns_ = 0;  // when the last accepted command was submitted
  std::string last_kind_;
};

}  // namespace pf::vehicle
