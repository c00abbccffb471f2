#include "vehicle_ctl/vehicle_ctl.hpp"

#include <cmath>
#include <sstream>

namespace pf::vehicle_ctl {
namespace {

constexpr std::size_t kSenderBound = 64;  // string<64> in the IDL

std::string seconds_text(double s) {
  std::ostringstream out;
  out << (std::round(s * 10.0) / 10.0) << " s";
  return out.str();
}

const char* yes_no(bool b) { return b ? "yes" : "no"; }

}  // namespace

std::optional<Action> parse_action(std::string_view subcommand) {
  if (subcommand == "arm") return Action::Arm;
  if (subcommand == "disarm") return Action::Disarm;
  if (subcommand == "kill") return Action::Kill;
  return std::nullopt;
}

const char* action_name(Action action) {
  switch (action) {
    case Action::Arm:
      return "arm";
    case Action::Disarm:
      return "disarm";
    case Action::Kill:
      return "kill";
  }
  return "?";
}

const char* control_name(Action action) {
  switch (action) {
    case Action::Arm:
      return "ARM";
    case Action::Disarm:
      return "DISARM";
    case Action::Kill:
      return "KILL";
  }
  return "?";
}

uint8_t control_code(Action action) {
  switch (action) {
    case Action::Arm:
      return pf::msg::CONTROL_ARM;
    case Action::Disarm:
      return pf::msg::CONTROL_DISARM;
    case Action::Kill:
      return pf::msg::CONTROL_KILL;
  }
  return pf::msg::CONTROL_KILL;
}

uint8_t wanted_arming(Action action) {
  switch (action) {
    case Action::Arm:
      return pf::msg::ARMING_ARMED;
    case Action::Disarm:
      return pf::msg::ARMING_DISARMED;
    case Action::Kill:
      return pf::msg::ARMING_KILLED;
  }
  return pf::msg::ARMING_KILLED;
}

const char* arming_name(uint8_t arming) {
  switch (arming) {
    case pf::msg::ARMING_DISARMED:
      return "disarmed";
    case pf::msg::ARMING_ARMED:
      return "armed";
    case pf::msg::ARMING_KILLED:
      return "killed";
    default:
      return "unknown";
  }
}

const char* mode_name(uint8_t mode) {
  switch (mode) {
    case pf::msg::MODE_IDLE:
      return "IDLE";
    case pf::msg::MODE_FLYING:
      return "FLYING";
    case pf::msg::MODE_FAILSAFE:
      return "FAILSAFE";
    default:
      return "UNKNOWN";
  }
}

std::string default_sender(const char* user, long pid) {
  const std::string who =
      (user != nullptr && *user != '\0') ? std::string(user) : "pid-" + std::to_string(pid);
  return ("pf-vehicle-ctl@" + who).substr(0, kSenderBound);
}

bool is_arm_refusal(const std::string& reason) {
  return reason.find("refused") != std::string::npos && reason.find("ARM from") != std::string::npos;
}

Judge::Judge(Action action, std::optional<pf::msg::VehicleStatus> before) : action_(action) {
  if (before) reason_before_ = before->reason().to_string();
}

Outcome Judge::judge(const pf::msg::VehicleStatus& status, double since_sent_s) const {
  if (status.arming() == wanted_arming(action_)) return Outcome::Confirmed;
  // A vehicle refuses only ARM: DISARM and KILL must work in every state.
  if (action_ != Action::Arm) return Outcome::Pending;
  const std::string reason = status.reason().to_string();
  if (!is_arm_refusal(reason)) return Outcome::Pending;
  const bool same_as_before = reason_before_ && *reason_before_ == reason;
  return !same_as_before || since_sent_s >= kRepeatedRefusalGraceS ? Outcome::Refused : Outcome::Pending;
}

ControllerAnswer controller_answer(const std::optional<pf::msg::ControllerStatus>& status) {
  if (!status) return ControllerAnswer::NotHeard;
  return status->mode() == pf::msg::MODE_FLYING ? ControllerAnswer::Flying : ControllerAnswer::NotFlying;
}

namespace {
bool controller_left_behind(const ControlReport& r) {
  return r.action == Action::Arm && r.outcome == Outcome::Confirmed &&
         r.controller == ControllerAnswer::NotFlying;
}
}  // namespace

int exit_code(const ControlReport& report) {
  return report.outcome == Outcome::Confirmed && !controller_left_behind(report) ? 0 : 1;
}

std::string no_vehicle_text(uint32_t vehicle, uint32_t domain, double waited_s) {
  return "no vehicle " + std::to_string(vehicle) + " on domain " + std::to_string(domain) +
         " (no pf/vehicle/status within " + seconds_text(waited_s) + ")";
}

namespace {

const char* result_name(const ControlReport& r) {
  if (controller_left_behind(r)) return "controller-not-flying";
  switch (r.outcome) {
    case Outcome::Confirmed:
      return arming_name(wanted_arming(r.action));
    case Outcome::Refused:
      return "refused";
    case Outcome::Pending:
      break;
  }
  if (r.interrupted) return "interrupted";
  if (!r.latest) return r.sent ? "not-confirmed" : "no-vehicle";
  return "timeout";
}

}  // namespace

std::string report_text(const ControlReport& r) {
  const std::string control = control_name(r.action);
  const std::string vehicle = "vehicle " + std::to_string(r.vehicle);
  if (controller_left_behind(r)) {
    std::string text = vehicle + " armed, but the controller did not take the ARM within " +
                       seconds_text(r.timeout_s) + ": controller " + mode_name(r.controller_status->mode());
    const std::string reason = r.controller_status->mode_reason().to_string();
    return reason.empty() ? text : text + ": " + reason;
  }
  switch (r.outcome) {
    case Outcome::Confirmed:
      return arming_name(wanted_arming(r.action));
    case Outcome::Refused:
      return vehicle + ": " + r.latest->reason().to_string();
    case Outcome::Pending:
      break;
  }
  if (r.interrupted) {
    return r.sent ? control + " sent, interrupted before " + vehicle + " confirmed it"
                  : "interrupted before " + control + " was sent";
  }
  if (!r.latest) {
    if (!r.sent) return no_vehicle_text(r.vehicle, r.domain, r.timeout_s);
    return control + " sent to " + vehicle + " on domain " + std::to_string(r.domain) +
           " but not confirmed: no pf/vehicle/status within " + seconds_text(r.timeout_s) +
           (r.reader_matched ? "" : ", and no reader of pf/vehicle/control had matched");
  }
  return control + " not confirmed within " + seconds_text(r.timeout_s) + ": " + vehicle + " is " +
         arming_name(r.latest->arming()) + ": " + r.latest->reason().to_string();
}

nlohmann::json report_json(const ControlReport& r) {
  nlohmann::json out;
  out["action"] = action_name(r.action);
  out["ok"] = r.outcome == Outcome::Confirmed;
  out["result"] = result_name(r);
  out["sent"] = r.sent;
  out["vehicle"] = r.vehicle;
  out["domain"] = r.domain;
  out["message"] = report_text(r);
  out["status"] = r.latest ? vehicle_json(*r.latest) : nlohmann::json(nullptr);
  out["controller"] = r.controller_status ? controller_json(*r.controller_status) : nlohmann::json(nullptr);
  return out;
}

namespace {

std::string missing_text(const pf::msg::VehicleStatus& v, const std::optional<pf::msg::ControllerStatus>& c) {
  if (v.arming() == pf::msg::ARMING_KILLED) return "killed: needs DISARM, then ARM";
  if (!v.command_fresh()) return "no fresh command from the controller";
  std::string text = "the controller's inputs (pose, IMU, set-point) are not all fresh";
  if (c) {
    const std::string reason = c->mode_reason().to_string();
    text += std::string(" (controller ") + mode_name(c->mode()) + (reason.empty() ? "" : ": " + reason) + ")";
  }
  return text;
}

}  // namespace

std::string readiness_text(const pf::msg::VehicleStatus& vehicle,
                           const std::optional<pf::msg::ControllerStatus>& controller, double waited_s,
                           double limit_s) {
  return "vehicle " + std::to_string(vehicle.vehicle_id()) + " not armable yet (" + seconds_text(waited_s) +
         " of " + seconds_text(limit_s) + "): " + missing_text(vehicle, controller) +
         "; vehicle says: " + vehicle.reason().to_string();
}

nlohmann::json readiness_json(const pf::msg::VehicleStatus& vehicle,
                              const std::optional<pf::msg::ControllerStatus>& controller, double waited_s,
                              double limit_s) {
  nlohmann::json out;
  out["waiting"] = "armable";
  out["waited_s"] = waited_s;
  out["limit_s"] = limit_s;
  out["missing"] = missing_text(vehicle, controller);
  out["vehicle"] = vehicle_json(vehicle);
  out["controller"] = controller ? controller_json(*controller) : nlohmann::json(nullptr);
  return out;
}

nlohmann::json vehicle_json(const pf::msg::VehicleStatus& s) {
  nlohmann::json out;
  out["vehicle_id"] = s.vehicle_id();
  out["stamp_ns"] = s.stamp_ns();
  out["arming"] = arming_name(s.arming());
  out["arming_code"] = s.arming();
  out["motors_on"] = s.motors_on();
  out["command_fresh"] = s.command_fresh();
  out["commands_late"] = s.commands_late();
  out["armable"] = s.armable();
  out["commands_accepted"] = s.commands_accepted();
  out["commands_refused"] = s.commands_refused();
  out["commands_clamped"] = s.commands_clamped();
  out["deadline_misses"] = s.deadline_misses();
  out["stale_cuts"] = s.stale_cuts();
  out["last_control_sender"] = s.last_control_sender().to_string();
  out["reason"] = s.reason().to_string();
  return out;
}

nlohmann::json controller_json(const pf::msg::ControllerStatus& s) {
  nlohmann::json out;
  out["vehicle_id"] = s.vehicle_id();
  out["stamp_ns"] = s.stamp_ns();
  out["mode"] = mode_name(s.mode());
  out["mode_code"] = s.mode();
  out["inputs_fresh"] = s.inputs_fresh();
  out["mode_reason"] = s.mode_reason().to_string();
  out["setpoints_rejected"] = s.setpoints_rejected();
  return out;
}

std::string status_text(uint32_t vehicle, const std::optional<pf::msg::VehicleStatus>& v,
                        const std::optional<pf::msg::ControllerStatus>& c) {
  std::ostringstream out;
  out << "vehicle " << vehicle << ": ";
  if (v) {
    const std::string sender = v->last_control_sender().to_string();
    out << arming_name(v->arming()) << ", motors " << (v->motors_on() ? "on" : "off") << ", commands fresh "
        << yes_no(v->command_fresh()) << ", late " << yes_no(v->commands_late()) << ", armable "
        << yes_no(v->armable()) << "\n"
        << "  reason: " << v->reason().to_string() << "\n"
        << "  last control from: " << (sender.empty() ? "(none)" : sender) << "\n"
        << "  commands: " << v->commands_accepted() << " accepted, " << v->commands_refused() << " refused, "
        << v->commands_clamped() << " clamped; " << v->deadline_misses() << " deadline misses, "
        << v->stale_cuts() << " stale cuts\n";
  } else {
    out << "no pf/vehicle/status heard\n";
  }
  out << "controller: ";
  if (c) {
    const std::string reason = c->mode_reason().to_string();
    out << mode_name(c->mode()) << ", inputs fresh " << yes_no(c->inputs_fresh()) << "\n"
        << "  reason: " << (reason.empty() ? "(none)" : reason) << "\n";
  } else {
    out << "no pf/controller/status heard\n";
  }
  return out.str();
}

nlohmann::json status_json(uint32_t vehicle, const std::optional<pf::msg::VehicleStatus>& v,
                           const std::optional<pf::msg::ControllerStatus>& c) {
  nlohmann::json out;
  out["vehicle_id"] = vehicle;
  out["vehicle"] = v ? vehicle_json(*v) : nlohmann::json(nullptr);
  out["controller"] = c ? controller_json(*c) : nlohmann::json(nullptr);
  return out;
}

std::string watch_key(const std::optional<pf::msg::VehicleStatus>& v,
                      const std::optional<pf::msg::ControllerStatus>& c) {
  std::ostringstream key;
  if (v) {
    key << int(v->arming()) << v->motors_on() << v->command_fresh() << v->commands_late() << v->armable()
        << '|' << v->reason().to_string() << '|' << v->last_control_sender().to_string();
  }
  key << '#';
  if (c) key << int(c->mode()) << c->inputs_fresh() << '|' << c->mode_reason().to_string();
  return key.str();
}

}  // namespace pf::vehicle_ctl
