#include "px4_emulator/commander.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

namespace pf::px4emu {
namespace {

constexpr float kCustomModeEnabled = 1.0f;  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED in param1
// PX4 custom main/sub modes in DO_SET_MODE param2/param3.
constexpr int kMainPosctl = 3, kMainAuto = 4, kMainOffboard = 6;
constexpr int kAutoSubLoiter = 3, kAutoSubLand = 6;

bool near(float v, int target) {
  return std::isfinite(v) && std::lround(v) == target && std::abs(v - target) < 1e-3f;
}

// Seconds from `since` to `now`; 0 if the wall clock stepped back in between.
double elapsed_s(std::uint64_t now, std::uint64_t since) {
  return now > since ? static_cast<double>(now - since) * 1e-6 : 0.0;
}

template <class T>
void push_capped(std::vector<T>& v, T item) {
  if (v.size() >= CommanderStats::kLogCap) v.erase(v.begin());
  v.push_back(std::move(item));
}

}  // namespace

std::string nav_state_name(std::uint8_t s) {
  switch (s) {
    case nav::kPosctl:
      return "POSCTL";
    case nav::kAutoLoiter:
      return "AUTO_LOITER";
    case nav::kDescend:
      return "DESCEND";
    case nav::kTermination:
      return "TERMINATION";
    case nav::kOffboard:
      return "OFFBOARD";
    case nav::kAutoLand:
      return "AUTO_LAND";
    default:
      return "NAV_STATE_" + std::to_string(s);
  }
}

std::string result_name(std::uint8_t r) {
  switch (r) {
    case result::kAccepted:
      return "ACCEPTED";
    case result::kTemporarilyRejected:
      return "TEMPORARILY_REJECTED";
    case result::kDenied:
      return "DENIED";
    case result::kUnsupported:
      return "UNSUPPORTED";
    default:
      return "RESULT_" + std::to_string(r);
  }
}

std::optional<FailsafeAction> parse_failsafe_action(const std::string& t) {
  if (t == "land") return FailsafeAction::Land;
  if (t == "hold") return FailsafeAction::Hold;
  if (t == "descend") return FailsafeAction::Descend;
  if (t == "terminate") return FailsafeAction::Terminate;
  if (t == "disarm") return FailsafeAction::Disarm;
  return std::nullopt;
}

std::string to_string(FailsafeAction a) {
  switch (a) {
    case FailsafeAction::Land:
      return "land";
    case FailsafeAction::Hold:
      return "hold";
    case FailsafeAction::Descend:
      return "descend";
    case FailsafeAction::Terminate:
      return "terminate";
    case FailsafeAction::Disarm:
      return "disarm";
  }
  return "?";
}

std::string to_string(Behaviour b) {
  switch (b) {
    case Behaviour::MotorsOff:
      return "motors_off";
    case Behaviour::Offboard:
      return "offboard";
    case Behaviour::Land:
      return "land";
    case Behaviour::Descend:
      return "descend";
    case Behaviour::Hold:
      return "hold";
  }
  return "?";
}

Commander::Commander(const CommanderParams& params)
    : params_(params), nav_state_(params.boot_nav_state), user_intention_(params.boot_nav_state) {}

void Commander::on_offboard_control_mode(const OffboardControlMode& m, std::uint64_t now_us) {
  ++stats_.heartbeats;
  if (!m.any()) {
    // PX4's offboard check wants at least one flag; an all-false heartbeat keeps nothing alive.
    ++stats_.heartbeats_without_flag;
    return;
  }
  last_flagged_heartbeat_us_ = now_us;
  last_flagged_heartbeat_ = m;
  heartbeat_stamp_offset_us_ = static_cast<std::int64_t>(m.timestamp) - static_cast<std::int64_t>(now_us);
}

bool Commander::offboard_available(std::uint64_t now_us) const {
  if (!last_flagged_heartbeat_us_) return false;
  return heartbeat_age_s(now_us) < params_.com_of_loss_t_s;
}

double Commander::heartbeat_age_s(std::uint64_t now_us) const {
  if (!last_flagged_heartbeat_us_) return -1.0;
  return elapsed_s(now_us, *last_flagged_heartbeat_us_);
}

bool Commander::thrust_torque_mode() const {
  // PX4 takes the first true flag in message order; anything above thrust_and_torque runs PX4's
  // own controllers, which then own the thrust/torque setpoints.
  const auto& h = last_flagged_heartbeat_;
  if (h.position || h.velocity || h.acceleration || h.attitude || h.body_rate) return false;
  return h.thrust_and_torque || h.actuator;
}

Commander::SetpointUse Commander::on_setpoint(Eigen::Vector3d& held, SetpointCounts& counts,
                                              const Eigen::Vector3d& xyz, std::uint64_t now_us) {
  ++counts.received;
  if (!armed() || nav_state_ != nav::kOffboard) {
    ++counts.ignored_not_offboard_armed;
    if (!stats_.first_ignored_setpoint_us) stats_.first_ignored_setpoint_us = now_us;
    return SetpointUse::NotOffboardArmed;
  }
  if (!thrust_torque_mode()) {
    ++counts.ignored_control_mode;
    if (!stats_.first_ignored_setpoint_us) stats_.first_ignored_setpoint_us = now_us;
    return SetpointUse::ControlMode;
  }
  ++counts.applied;
  held = xyz;
  return SetpointUse::Applied;
}

Commander::SetpointUse Commander::on_thrust_setpoint(const Eigen::Vector3d& xyz, std::uint64_t now_us) {
  return on_setpoint(thrust_, stats_.thrust, xyz, now_us);
}

Commander::SetpointUse Commander::on_torque_setpoint(const Eigen::Vector3d& xyz, std::uint64_t now_us) {
  return on_setpoint(torque_, stats_.torque, xyz, now_us);
}

Behaviour Commander::behaviour() const {
  if (!armed()) return Behaviour::MotorsOff;
  switch (nav_state_) {
    case nav::kTermination:
      return Behaviour::MotorsOff;
    case nav::kOffboard:
      return thrust_torque_mode() ? Behaviour::Offboard : Behaviour::Hold;
    case nav::kAutoLand:
      return Behaviour::Land;
    case nav::kDescend:
      return Behaviour::Descend;
    default:
      return Behaviour::Hold;  // POSCTL with centred sticks, LOITER
  }
}

std::optional<VehicleCommandAck> Commander::on_command(const VehicleCommand& c, std::uint64_t now_us) {
  const bool for_us = c.target_system == params_.system_id &&
                      (c.target_component == 0 || c.target_component == params_.component_id);
  if (!for_us) {
    ++stats_.commands_other_target;
    return std::nullopt;
  }
  ++stats_.commands;
  std::string note;
  const std::uint8_t res = handle(c, now_us, &note);
  ++stats_.command_results[c.command][res];
  push_capped(stats_.command_log, CommandRecord{now_us, c.command, c.param1, c.param2, res, note});
  if (res == result::kAccepted) {
    spdlog::info("command {} ({}, {}) accepted{}", c.command, c.param1, c.param2,
                 note.empty() ? "" : ": " + note);
  } else {
    spdlog::warn("command {} ({}, {}) {}: {}", c.command, c.param1, c.param2, result_name(res), note);
  }
  VehicleCommandAck ack;
  ack.timestamp = now_us;
  ack.command = c.command;
  ack.result = res;
  ack.target_system = c.source_system;
  ack.target_component = c.source_component;
  ack.from_external = false;
  return ack;
}

std::uint8_t Commander::handle(const VehicleCommand& c, std::uint64_t now_us, std::string* note) {
  switch (c.command) {
    case cmd::kComponentArmDisarm: {
      if (near(c.param1, 1)) {
        if (armed()) return result::kAccepted;
        if (nav_state_ == nav::kTermination) {
          *note = "flight terminated: restart the emulator";
          return result::kDenied;
        }
        // No RC and no manual mode here: the only mode a vehicle can be armed in is OFFBOARD with its signal.
        if (nav_state_ != nav::kOffboard) {
          *note = "arming needs nav_state OFFBOARD (now " + nav_state_name(nav_state_) + ")";
          return result::kDenied;
        }
        if (!offboard_available(now_us)) {
          *note = "no offboard signal";
          return result::kDenied;
        }
        arm(now_us, c.from_external ? reason::kCommandExternal : reason::kCommandInternal, "command");
        return result::kAccepted;
      }
      if (near(c.param1, 0)) {
        if (!armed()) return result::kAccepted;
        const bool forced = near(c.param2, static_cast<int>(cmd::kForceDisarmMagic));
        if (!forced && !landed_ && nav_state_ != nav::kTermination) {
          *note = "Disarming denied: not landed (param2 = 21196 forces)";
          return result::kDenied;
        }
        disarm(now_us, c.from_external ? reason::kCommandExternal : reason::kCommandInternal,
               forced ? "forced command" : "command");
        return result::kAccepted;
      }
      *note = "param1 must be 0 or 1";
      return result::kDenied;
    }
    case cmd::kDoSetMode: {
      if (!near(c.param1, static_cast<int>(kCustomModeEnabled))) {
        *note = "only custom modes (param1 = 1) are emulated";
        return result::kUnsupported;
      }
      if (near(c.param2, kMainOffboard))
        return request_nav_state(nav::kOffboard, "DO_SET_MODE", now_us, note);
      if (near(c.param2, kMainPosctl)) return request_nav_state(nav::kPosctl, "DO_SET_MODE", now_us, note);
      if (near(c.param2, kMainAuto) && near(c.param3, kAutoSubLand))
        return request_nav_state(nav::kAutoLand, "DO_SET_MODE", now_us, note);
      if (near(c.param2, kMainAuto) && near(c.param3, kAutoSubLoiter))
        return request_nav_state(nav::kAutoLoiter, "DO_SET_MODE", now_us, note);
      *note = "main mode not emulated";
      return result::kUnsupported;
    }
    case cmd::kNavLand:
      return request_nav_state(nav::kAutoLand, "NAV_LAND", now_us, note);
    case cmd::kDoFlightTermination: {
      if (!(c.param1 > 0.5f)) {
        *note = "param1 <= 0.5: nothing to do (termination cannot be undone)";
        return result::kDenied;
      }
      return request_nav_state(nav::kTermination, "DO_FLIGHTTERMINATION", now_us, note);
    }
    case cmd::kSetNavState: {
      const long n = std::isfinite(c.param1) ? std::lround(c.param1) : -1;
      for (std::uint8_t s : {nav::kPosctl, nav::kAutoLoiter, nav::kDescend, nav::kTermination, nav::kOffboard,
                             nav::kAutoLand}) {
        if (n == s) return request_nav_state(s, "SET_NAV_STATE", now_us, note);
      }
      *note = "nav_state " + std::to_string(n) + " not emulated";
      return result::kUnsupported;
    }
    default:
      *note = "command not emulated";
      return result::kUnsupported;
  }
}

std::uint8_t Commander::request_nav_state(std::uint8_t target, const std::string& via, std::uint64_t now_us,
                                          std::string* note) {
  if (nav_state_ == nav::kTermination && target != nav::kTermination) {
    *note = "flight terminated: restart the emulator";
    return result::kDenied;
  }
  if (target == nav::kOffboard && !offboard_available(now_us)) {
    const double age = heartbeat_age_s(now_us);
    *note = age < 0 ? "no offboard signal (no OffboardControlMode with a true flag received)"
                    : "no offboard signal (last heartbeat " + std::to_string(age) + " s ago)";
    return result::kTemporarilyRejected;
  }
  user_intention_ = target;
  set_failsafe(false);  // a mode the user selects ends a failsafe, as taking over does in PX4
  if (target == nav_state_) return result::kAccepted;
  if (nav_state_ == nav::kOffboard) {
    push_capped(stats_.offboard_exits, OffboardExit{now_us, heartbeat_age_s(now_us), via, target});
  }
  if (target == nav::kOffboard) {
    // Setpoints are held only from this entry on; none carried over from before.
    thrust_.setZero();
    torque_.setZero();
    push_capped(stats_.offboard_entries, OffboardEntry{now_us, via});
  }
  set_nav_state(target, now_us, via);
  return result::kAccepted;
}

void Commander::set_nav_state(std::uint8_t s, std::uint64_t now_us, const std::string& why) {
  if (s == nav_state_) return;
  spdlog::info("nav_state {} -> {} ({})", nav_state_name(nav_state_), nav_state_name(s), why);
  nav_state_ = s;
  nav_state_timestamp_us_ = now_us;
  ++version_;
}

void Commander::set_failsafe(bool on) {
  if (failsafe_ == on) return;
  failsafe_ = on;
  ++version_;
}

void Commander::arm(std::uint64_t now_us, std::uint8_t why_code, const std::string& why) {
  arming_state_ = kArmingArmed;
  armed_time_us_ = now_us;
  takeoff_time_us_ = 0;
  taken_off_since_arming_ = false;
  latest_arming_reason_ = why_code;
  landed_since_us_ = landed_ ? std::optional<std::uint64_t>(now_us) : std::nullopt;
  thrust_.setZero();
  torque_.setZero();
  ++version_;
  push_capped(stats_.arming_changes, ArmingChange{now_us, true, why_code, why});
  spdlog::info("armed ({})", why);
}

void Commander::disarm(std::uint64_t now_us, std::uint8_t why_code, const std::string& why) {
  arming_state_ = kArmingDisarmed;
  armed_time_us_ = 0;
  takeoff_time_us_ = 0;
  taken_off_since_arming_ = false;
  latest_disarming_reason_ = why_code;
  thrust_.setZero();
  torque_.setZero();
  set_failsafe(false);  // failsafe actions only exist while armed
  ++version_;
  push_capped(stats_.arming_changes, ArmingChange{now_us, false, why_code, why});
  spdlog::info("disarmed ({})", why);
}

void Commander::apply_failsafe(std::uint64_t now_us, double age_s) {
  std::uint8_t target = nav::kAutoLand;
  switch (params_.failsafe_action) {
    case FailsafeAction::Land:
      target = nav::kAutoLand;
      break;
    case FailsafeAction::Hold:
      target = nav::kAutoLoiter;
      break;
    case FailsafeAction::Descend:
      target = nav::kDescend;
      break;
    case FailsafeAction::Terminate:
      target = nav::kTermination;
      break;
    case FailsafeAction::Disarm:
      target = nav::kAutoLand;
      break;  // disarmed below; the mode only says where it went
  }
  push_capped(stats_.offboard_exits, OffboardExit{now_us, age_s, "offboard signal lost", target});
  spdlog::warn(
      "offboard signal lost: last OffboardControlMode {:.3f} s ago (COM_OF_LOSS_T {:.3f} s): failsafe {}",
      age_s, params_.com_of_loss_t_s, to_string(params_.failsafe_action));
  set_failsafe(true);
  set_nav_state(target, now_us, "failsafe: offboard signal lost");
  if (params_.failsafe_action == FailsafeAction::Disarm) disarm(now_us, reason::kCommandInternal, "failsafe");
}

void Commander::tick(std::uint64_t now_us, bool landed) {
  if (nav_state_ == nav::kOffboard && !offboard_available(now_us)) {
    const double age = heartbeat_age_s(now_us);
    if (armed()) {
      apply_failsafe(now_us, age);
    } else {
      // Disarmed there is nothing to protect: the mode just falls back, no failsafe.
      push_capped(stats_.offboard_exits,
                  OffboardExit{now_us, age, "offboard signal lost while disarmed", params_.boot_nav_state});
      spdlog::info("offboard signal lost while disarmed (last heartbeat {:.3f} s ago)", age);
      user_intention_ = params_.boot_nav_state;
      set_nav_state(params_.boot_nav_state, now_us, "offboard signal lost while disarmed");
    }
  }

  if (landed != landed_) {
    landed_ = landed;
    if (!landed && armed() && !taken_off_since_arming_) {
      taken_off_since_arming_ = true;
      takeoff_time_us_ = now_us;
    }
    landed_since_us_ = landed ? std::optional<std::uint64_t>(now_us) : std::nullopt;
  }
  if (!armed()) return;
  if (taken_off_since_arming_ && landed_ && landed_since_us_ && params_.com_disarm_land_s > 0 &&
      elapsed_s(now_us, *landed_since_us_) >= params_.com_disarm_land_s) {
    disarm(now_us, reason::kAutoDisarmLand, "auto disarm after landing");
  } else if (!taken_off_since_arming_ && params_.com_disarm_prflt_s > 0 &&
             elapsed_s(now_us, armed_time_us_) >= params_.com_disarm_prflt_s) {
    disarm(now_us, reason::kAutoDisarmPreflight, "auto disarm: no takeoff within COM_DISARM_PRFLT");
  }
}

}  // namespace pf::px4emu
