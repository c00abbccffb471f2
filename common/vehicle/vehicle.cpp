#include "vehicle/vehicle.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace pf::vehicle {

const char* to_string(Arming arming) {
  switch (arming) {
    case Arming::Disarmed:
      return "disarmed";
    case Arming::Armed:
      return "armed";
    case Arming::Killed:
      return "killed";
  }
  return "?";
}

const char* to_string(ControlAction action) {
  switch (action) {
    case ControlAction::Arm:
      return "ARM";
    case ControlAction::Disarm:
      return "DISARM";
    case ControlAction::Kill:
      return "KILL";
  }
  return "?";
}

const char* to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::Applied:
      return "applied";
    case Verdict::Clamped:
      return "clamped to the vehicle's limits";
    case Verdict::NotFinite:
      return "not finite";
    case Verdict::NotArmed:
      return "vehicle not armed";
    case Verdict::Killed:
      return "vehicle killed";
    case Verdict::Stale:
      return "stale";
  }
  return "?";
}

namespace {
uint64_t seconds_to_ns(double s) { return static_cast<uint64_t>(std::llround(s * 1e9)); }
std::string seconds(double s) { return fmt::format("{:.3f} s", s); }
}  // namespace

Vehicle::Vehicle(const SafetyConfig& config)
    : config_(config),
      timeout_ns_(seconds_to_ns(config.command_timeout_s)),
      disarm_ns_(seconds_to_ns(config.disarm_after_stale_s)),
      late_ns_(seconds_to_ns(config.command_late_s)) {
  status_.reason = "disarmed: waiting for ARM";
}

double Vehicle::age_s(uint64_t since_ns, uint64_t now_ns) const {
  return now_ns >= since_ns ? static_cast<double>(now_ns - since_ns) * 1e-9 : 0.0;
}

Verdict Vehicle::submit(const Command& c, uint64_t now_ns) {
  std::lock_guard lock(mutex_);
  if (!std::isfinite(c.thrust) || !c.torque_body.allFinite()) {
    ++status_.commands_refused;
    set_reason_locked(
        "refused a non-finite command (state stamp " + std::to_string(c.state_stamp_ns) + " ns)",
        "non-finite");
    return Verdict::NotFinite;
  }
  have_seen_ = true;
  last_seen_stamp_ns_ = c.state_stamp_ns;
  last_seen_ready_ = c.controller_ready;
  // A command answering a state sample older than the timeout would steer by the past.
  if (now_ns > c.state_stamp_ns && now_ns - c.state_stamp_ns > timeout_ns_) {
    ++status_.commands_refused;
    set_reason_locked("refused a stale command: it answers a state " +
                          seconds(age_s(c.state_stamp_ns, now_ns)) + " old (limit " +
                          seconds(config_.command_timeout_s) + ")",
                      "stale-command");
    return Verdict::Stale;
  }
  if (status_.arming != Arming::Armed) {
    ++status_.commands_refused;
    return status_.arming == Arming::Killed ? Verdict::Killed : Verdict::NotArmed;
  }
  ActuatorSetpoint s{c.thrust, c.torque_body};
  bool clamped = false;
  if (config_.limits_enabled) {
    const ActuatorSetpoint raw = s;
    s.thrust = std::clamp(s.thrust, config_.min_thrust_n, config_.max_thrust_n);
    for (int i = 0; i < 3; ++i)
      s.torque_body[i] = std::clamp(s.torque_body[i], -config_.max_torque_nm, config_.max_torque_nm);
    clamped = s.thrust != raw.thrust || s.torque_body != raw.torque_body;
  }
  ++status_.commands_accepted;
  if (clamped) ++status_.commands_clamped;
  have_accepted_ = true;
  last_accepted_ns_ = now_ns;
  set_late_locked(false);
  apply(s);
  if (!status_.motors_on) {
    status_.motors_on = true;
    set_reason_locked("armed: applying commands");
  }
  return clamped ? Verdict::Clamped : Verdict::Applied;
}

bool Vehicle::armable_locked(uint64_t now_ns, std::string* why) const {
  auto refuse = [&](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (status_.arming == Arming::Killed) return refuse("killed: send DISARM, then ARM");
  // The backend first: a vehicle that is not there (an autopilot not heard) explains everything after.
  if (std::string backend; !backend_armable(now_ns, &backend)) return refuse(backend);
  if (!have_seen_) return refuse("no command from the controller yet");
  const double age = age_s(last_seen_stamp_ns_, now_ns);
  if (now_ns > last_seen_stamp_ns_ && now_ns - last_seen_stamp_ns_ > timeout_ns_) {
    return refuse("commands stale: the last one answers a state " + seconds(age) + " old (limit " +
                  seconds(config_.command_timeout_s) + ")");
  }
  if (!last_seen_ready_)
    return refuse("controller not ready: its inputs (pose, IMU, set-point) are not all fresh");
  if (why) why->clear();
  return true;
}

bool Vehicle::armable(uint64_t now_ns, std::string* why) const {
  std::lock_guard lock(mutex_);
  return armable_locked(now_ns, why);
}

ControlResult Vehicle::control(ControlAction action, const std::string& sender, uint64_t now_ns) {
  std::lock_guard lock(mutex_);
  status_.last_control_sender = sender;
  const std::string who = std::string(to_string(action)) + " from " + (sender.empty() ? "(unnamed)" : sender);
  switch (action) {
    case ControlAction::Kill:
      cut_locked("");
      set_arming_locked(Arming::Killed, who + ": motors cut, latched until DISARM then ARM");
      return {true, status_.reason};
    case ControlAction::Disarm:
      cut_locked("");
      set_arming_locked(Arming::Disarmed, who + ": motors off");
      return {true, status_.reason};
    case ControlAction::Arm: {
      if (status_.arming == Arming::Armed) return {true, "already armed"};
      std::string why;
      if (!armable_locked(now_ns, &why)) {
        set_reason_locked(who + " refused: " + why, "arm-refused:" + why.substr(0, why.find(':')));
        return {false, why};
      }
      // The staleness timer starts from the arming, not from a command accepted before a DISARM.
      have_accepted_ = false;
      set_arming_locked(Arming::Armed, who + ": armed");
      return {true, status_.reason};
    }
  }
  return {false, "unknown action"};
}

void Vehicle::tick(uint64_t now_ns) {
  std::lock_guard lock(mutex_);
  staleness_locked(now_ns);
}

void Vehicle::deadline_missed(uint64_t now_ns) {
  std::lock_guard lock(mutex_);
  ++status_.deadline_misses;
  staleness_locked(now_ns);
}

void Vehicle::staleness_locked(uint64_t now_ns) {
  if (status_.arming != Arming::Armed) return;
  // Armed but nothing accepted yet counts from the arming; have_accepted_ is false only then.
  if (!have_accepted_) {
    have_accepted_ = true;
    last_accepted_ns_ = now_ns;
    return;
  }
  if (now_ns <= last_accepted_ns_) return;
  const uint64_t age = now_ns - last_accepted_ns_;
  if (late_ns_ > 0 && age > late_ns_ && status_.motors_on) set_late_locked(true);
  if (age > disarm_ns_) {
    cut_locked("");
    set_arming_locked(Arming::Disarmed,
                      "commands stale for " + seconds(age * 1e-9) + ": disarmed, a new ARM is needed");
  } else if (age > timeout_ns_ && status_.motors_on) {
    ++status_.stale_cuts;
    cut_locked("commands stale (" + seconds(age * 1e-9) + ", limit " + seconds(config_.command_timeout_s) +
               "): motors cut");
  }
}

void Vehicle::set_late_locked(bool late) {
  if (status_.commands_late == late) return;
  status_.commands_late = late;
  ++status_.version;
}

void Vehicle::cut_locked(const std::string& reason) {
  cut_motors();
  status_.motors_on = false;
  set_late_locked(false);
  if (!reason.empty()) set_reason_locked(reason);
}

void Vehicle::set_arming_locked(Arming arming, const std::string& reason) {
  const bool changed = status_.arming != arming;
  status_.arming = arming;
  set_reason_locked(reason);
  if (changed) {
    spdlog::info("vehicle {}: {}", to_string(arming), reason);
    on_arming_changed(arming, reason);
  }
}

void Vehicle::set_reason_locked(const std::string& reason, const std::string& kind) {
  const std::string& k = kind.empty() ? reason : kind;
  status_.reason = reason;
  // Logged and published once per kind: a flood of bad commands must not flood the log.
  if (k == last_kind_) return;
  last_kind_ = k;
  ++status_.version;
  if (reason.find("refused") != std::string::npos || reason.find("stale") != std::string::npos) {
    spdlog::warn("vehicle: {}", reason);
  }
}

VehicleStatus Vehicle::status(uint64_t now_ns) const {
  VehicleStatus s;
  fill_status(s, now_ns);
  return s;
}

void Vehicle::fill_status(VehicleStatus& s, uint64_t now_ns) const {
  std::lock_guard lock(mutex_);
  s = status_;
  s.command_fresh =
      have_seen_ && !(now_ns > last_seen_stamp_ns_ && now_ns - last_seen_stamp_ns_ > timeout_ns_);
  s.armable = status_.arming != Arming::Armed && armable_locked(now_ns, &s.not_armable);
  if (s.arming == Arming::Armed) s.not_armable.clear();
}

Arming Vehicle::arming() const {
  std::lock_guard lock(mutex_);
  return status_.arming;
}

}  // namespace pf::vehicle
