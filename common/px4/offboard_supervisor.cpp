#include "px4/offboard_supervisor.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "px4/px4_constants.hpp"

namespace pf::px4 {

namespace {
uint64_t ns(double seconds) { return static_cast<uint64_t>(seconds * 1e9); }
double s_between(uint64_t from_ns, uint64_t to_ns) {
  return to_ns >= from_ns ? static_cast<double>(to_ns - from_ns) * 1e-9 : 0.0;
}
}  // namespace

FailsafeAction parse_failsafe_action(const std::string& text) {
  if (text == "land") return FailsafeAction::Land;
  if (text == "hold") return FailsafeAction::Hold;
  if (text == "terminate") return FailsafeAction::Terminate;
  throw std::invalid_argument("unknown failsafe action '" + text + "' (known: land, hold, terminate)");
}

const char* to_string(FailsafeAction action) {
  switch (action) {
    case FailsafeAction::Land:
      return "land";
    case FailsafeAction::Hold:
      return "hold";
    case FailsafeAction::Terminate:
      return "terminate";
  }
  return "?";
}

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::Idle:
      return "idle";
    case Phase::RequestingOffboard:
      return "requesting OFFBOARD";
    case Phase::RequestingArm:
      return "requesting ARM";
    case Phase::Confirming:
      return "waiting for PX4 to report armed in OFFBOARD";
    case Phase::Offboard:
      return "offboard";
    case Phase::Failsafe:
      return "failsafe requested";
  }
  return "?";
}

OffboardSupervisor::OffboardSupervisor(const SupervisorConfig& config) : config_(config) {}

bool OffboardSupervisor::px4_fresh_locked(uint64_t now_ns) const {
  return status_ && s_between(status_ns_, now_ns) <= config_.px4_silent_after_s;
}

bool OffboardSupervisor::px4_in_offboard_locked() const {
  return status_ && status_->arming_state == kArmingStateArmed && status_->nav_state == kNavStateOffboard;
}

void OffboardSupervisor::event_locked(const std::string& text, bool warning, bool disarm_base) {
  events_.push_back({text, warning, disarm_base});
}

void OffboardSupervisor::end_attempt_locked(const std::string& why, bool warning, bool disarm_base) {
  phase_ = Phase::Idle;
  pending_.reset();
  event_locked(why, warning, disarm_base);
}

void OffboardSupervisor::on_px4_status(const Px4Status& status, uint64_t now_ns) {
  std::lock_guard lock(mutex_);
  const bool first = !status_;
  const bool changed = first || status_->arming_state != status.arming_state ||
                       status_->nav_state != status.nav_state || status_->failsafe != status.failsafe;
  status_ = status;
  status_ns_ = now_ns;
  if (silent_reported_) {
    silent_reported_ = false;
    event_locked("PX4 heard again");
  }
  if (changed) {
    event_locked(fmt::format(
        "PX4: {}, nav_state {} ({}){}", status.arming_state == kArmingStateArmed ? "armed" : "disarmed",
        status.nav_state, nav_state_name(status.nav_state), status.failsafe ? ", failsafe" : ""));
  }
  switch (phase_) {
    case Phase::RequestingOffboard:
    case Phase::RequestingArm:
    case Phase::Confirming:
      if (px4_in_offboard_locked()) {
        phase_ = Phase::Offboard;
        pending_.reset();
        event_locked("PX4 armed in OFFBOARD: thrust and torque setpoints flow");
      }
      break;
    case Phase::Offboard:
      if (!px4_in_offboard_locked()) {
        end_attempt_locked(
            fmt::format("PX4 left OFFBOARD ({}, nav_state {} {}{}): setpoints stopped; OFFBOARD "
                        "is not re-entered without a new ARM",
                        status.arming_state == kArmingStateArmed ? "armed" : "disarmed", status.nav_state,
                        nav_state_name(status.nav_state), status.failsafe ? ", PX4 failsafe" : ""),
            true, true);
      }
      break;
    case Phase::Failsafe:
      if (!px4_in_offboard_locked() && !pending_) phase_ = Phase::Idle;
      break;
    case Phase::Idle:
      break;
  }
}

void OffboardSupervisor::on_ack(uint32_t command, uint8_t result, uint64_t /*now_ns*/) {
  std::lock_guard lock(mutex_);
  if (!pending_ || pending_->command.command != command) return;  // not ours, or a late duplicate
  if (result == kResultInProgress) return;
  const Px4Command sent = pending_->command;
  pending_.reset();
  const bool ok = result == kResultAccepted;
  const std::string what = fmt::format("{} ({})", command_name(command), command);
  switch (phase_) {
    case Phase::RequestingOffboard:
      if (!ok) {
        end_attempt_locked(fmt::format("PX4 refused OFFBOARD ({}: {}); is the heartbeat reaching it?", what,
                                       ack_result_name(result)),
                           true, true);
        return;
      }
      phase_ = Phase::RequestingArm;
      queued_.push_back({kCmdComponentArmDisarm, 1.0f, 0.0f, 0});
      return;
    case Phase::RequestingArm:
      if (!ok) {
        end_attempt_locked(fmt::format("PX4 refused ARM ({}: {})", what, ack_result_name(result)), true,
                           true);
        return;
      }
      phase_ = Phase::Confirming;
      return;
    case Phase::Failsafe:
      if (ok) {
        event_locked(fmt::format("PX4 accepted the failsafe ({})", what));
      } else {
        heartbeat_on_ = false;
        event_locked(
            fmt::format("PX4 refused the failsafe ({}: {}): heartbeat stopped, so PX4's own offboard-loss "
                        "failsafe (COM_OF_LOSS_T) takes over",
                        what, ack_result_name(result)),
            true);
      }
      return;
    default:
      if (!ok && sent.command == kCmdComponentArmDisarm)
        event_locked(fmt::format("PX4 refused DISARM ({}: {})", what, ack_result_name(result)), true);
      return;
  }
}

void OffboardSupervisor::request_arm(uint64_t now_ns) {
  std::lock_guard lock(mutex_);
  if (phase_ == Phase::Offboard || phase_ == Phase::RequestingOffboard || phase_ == Phase::RequestingArm ||
      phase_ == Phase::Confirming)
    return;
  if (!heartbeat_on_) {
    heartbeat_on_ = true;
    heartbeat_started_ = false;  // the warm-up counts again from the first new heartbeat
  }
  pending_.reset();
  phase_ = Phase::RequestingOffboard;
  (void)now_ns;
  event_locked("ARM: asking PX4 for OFFBOARD, then ARM");
}

void OffboardSupervisor::request_disarm(bool kill, uint64_t /*now_ns*/) {
  std::lock_guard lock(mutex_);
  pending_.reset();
  phase_ = Phase::Idle;
  queued_.push_back({kCmdComponentArmDisarm, 0.0f, kill ? kForceDisarmMagic : 0.0f, 0});
  event_locked(kill ? "KILL: setpoints stopped, PX4 asked for a forced disarm (motors stop, even in the air)"
                    : "DISARM: setpoints stopped, PX4 asked to disarm");
}

Px4Command OffboardSupervisor::failsafe_command() const {
  switch (config_.failsafe) {
    case FailsafeAction::Land:
      return {kCmdNavLand, 0.0f, 0.0f, 0};
    case FailsafeAction::Hold:
      return {kCmdSetNavState, static_cast<float>(kNavStateAutoLoiter), 0.0f, 0};
    case FailsafeAction::Terminate:
      return {kCmdDoFlightTermination, 1.0f, 0.0f, 0};
  }
  return {kCmdNavLand, 0.0f, 0.0f, 0};
}

void OffboardSupervisor::commands_lost(uint64_t /*now_ns*/) {
  std::lock_guard lock(mutex_);
  if (phase_ == Phase::Idle || phase_ == Phase::Failsafe) return;
  pending_.reset();
  phase_ = Phase::Failsafe;
  queued_.push_back(failsafe_command());
  event_locked(fmt::format("passiflight commands lost: setpoints stopped, PX4 asked to {}",
                           to_string(config_.failsafe)),
               true);
}

void OffboardSupervisor::send_locked(const Px4Command& command, uint64_t now_ns, Actions* actions) {
  actions->commands.push_back(command);
  pending_ = Pending{command, now_ns, 1};
}

OffboardSupervisor::Actions OffboardSupervisor::step(uint64_t now_ns) {
  std::lock_guard lock(mutex_);
  Actions actions;
  if (heartbeat_on_ &&
      (!heartbeat_started_ || s_between(last_heartbeat_ns_, now_ns) >= config_.heartbeat_period_s)) {
    actions.send_heartbeat = true;
    if (!heartbeat_started_) heartbeat_since_ns_ = now_ns;
    heartbeat_started_ = true;
    last_heartbeat_ns_ = now_ns;
  }
  for (const auto& c : queued_) send_locked(c, now_ns, &actions);
  queued_.clear();

  if (!px4_fresh_locked(now_ns) && status_ && !silent_reported_) {
    silent_reported_ = true;
    const std::string text =
        fmt::format("PX4 silent: no vehicle_status for {:.2f} s", s_between(status_ns_, now_ns));
    if (phase_ == Phase::Offboard || phase_ == Phase::Confirming || phase_ == Phase::RequestingArm ||
        phase_ == Phase::RequestingOffboard) {
      end_attempt_locked(text + ": setpoints stopped", true, true);
    } else {
      event_locked(text, true);
    }
  }

  if (phase_ == Phase::RequestingOffboard && !pending_ && heartbeat_started_ &&
      s_between(heartbeat_since_ns_, now_ns) >= config_.warmup_s) {
    send_locked({kCmdDoSetMode, kModeFlagCustomModeEnabled, kCustomMainModeOffboard, 0}, now_ns, &actions);
  }
  if (pending_ && s_between(pending_->sent_ns, now_ns) >= config_.ack_timeout_s) {
    const bool disarm =
        pending_->command.command == kCmdComponentArmDisarm && pending_->command.param1 == 0.0f;
    if (pending_->attempts < config_.command_attempts) {
      Px4Command again = pending_->command;
      again.confirmation = static_cast<uint8_t>(pending_->attempts);
      const int attempts = pending_->attempts + 1;
      actions.commands.push_back(again);
      pending_ = Pending{again, now_ns, attempts};
    } else {
      const std::string what = command_name(pending_->command.command);
      pending_.reset();
      if (phase_ == Phase::Failsafe) {
        heartbeat_on_ = false;
        event_locked(
            fmt::format("no ack from PX4 for the failsafe ({}) after {} attempts: heartbeat stopped, so "
                        "PX4's own offboard-loss failsafe (COM_OF_LOSS_T) takes over",
                        what, config_.command_attempts),
            true);
      } else if (phase_ == Phase::RequestingOffboard || phase_ == Phase::RequestingArm) {
        end_attempt_locked(
            fmt::format("no ack from PX4 for {} after {} attempts", what, config_.command_attempts), true,
            true);
      } else if (disarm) {
        event_locked(fmt::format("no ack from PX4 for DISARM after {} attempts", config_.command_attempts),
                     true);
      }
    }
  }
  if (phase_ == Phase::Confirming) {
    if (confirm_deadline_ns_ == 0) confirm_deadline_ns_ = now_ns + ns(config_.entry_timeout_s);
    if (now_ns > confirm_deadline_ns_) {
      confirm_deadline_ns_ = 0;
      end_attempt_locked(
          fmt::format("PX4 acked OFFBOARD and ARM but did not report armed in OFFBOARD within {:.1f} s",
                      config_.entry_timeout_s),
          true, true);
    }
  } else {
    confirm_deadline_ns_ = 0;
  }
  return actions;
}

bool OffboardSupervisor::setpoints_allowed(uint64_t now_ns) const {
  std::lock_guard lock(mutex_);
  return phase_ == Phase::Offboard && px4_in_offboard_locked() && px4_fresh_locked(now_ns);
}

bool OffboardSupervisor::px4_ready(uint64_t now_ns, std::string* why) const {
  std::lock_guard lock(mutex_);
  auto refuse = [&](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (!status_) return refuse("no vehicle_status from PX4 yet (is the Micro XRCE-DDS Agent running?)");
  if (!px4_fresh_locked(now_ns))
    return refuse(fmt::format("PX4 silent: no vehicle_status for {:.2f} s", s_between(status_ns_, now_ns)));
  if (!status_->preflight_checks_pass)
    return refuse("PX4's pre-flight checks fail (pre_flight_checks_pass = false)");
  // Armed before the heartbeat warmed up, the vehicle would sit armed on the ground while OFFBOARD
  // is requested, and a controller that expects its thrust to act would see a frozen vehicle.
  if (heartbeat_on_ && (!heartbeat_started_ || s_between(heartbeat_since_ns_, now_ns) < config_.warmup_s))
    return refuse(fmt::format("offboard heartbeat warming up ({:.2f} s of {:.2f} s)",
                              heartbeat_started_ ? s_between(heartbeat_since_ns_, now_ns) : 0.0,
                              config_.warmup_s));
  if (why) why->clear();
  return true;
}

Phase OffboardSupervisor::phase() const {
  std::lock_guard lock(mutex_);
  return phase_;
}

bool OffboardSupervisor::heartbeat_enabled() const {
  std::lock_guard lock(mutex_);
  return heartbeat_on_;
}

std::optional<Px4Status> OffboardSupervisor::last_status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

std::vector<SupervisorEvent> OffboardSupervisor::take_events() {
  std::lock_guard lock(mutex_);
  std::vector<SupervisorEvent> out;
  out.swap(events_);
  return out;
}

}  // namespace pf::px4
