#pragma once
// pf-vehicle-ctl's decisions, apart from DDS so that they are tested directly: which control a
// subcommand sends, when a vehicle status answers it, and every line the tool prints. The
// messages are the generated IDL types (plain data, no DDS entity involved).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "passiflight.h"

namespace pf::vehicle_ctl {

enum class Action : uint8_t { Arm, Disarm, Kill };

std::optional<Action> parse_action(std::string_view subcommand);  // "arm" | "disarm" | "kill"
const char* action_name(Action action);                           // "arm"
const char* control_name(Action action);  // "ARM", as the vehicle names it in its reasons
uint8_t control_code(Action action);      // pf::msg::CONTROL_*
uint8_t wanted_arming(Action action);     // the pf::msg::ARMING_* that confirms it
const char* arming_name(uint8_t arming);  // "disarmed" | "armed" | "killed" | "unknown"
const char* mode_name(uint8_t mode);      // "IDLE" | "FLYING" | "FAILSAFE" | "UNKNOWN"

// "pf-vehicle-ctl@USER", or "pf-vehicle-ctl@pid-PID" without a user name; cut to the IDL's 64.
std::string default_sender(const char* user, long pid);

// A reason the vehicle gives for refusing an ARM ("ARM from X refused: ..."). Other refusals
// (stale or non-finite commands) are about commands, not about the ARM.
bool is_arm_refusal(const std::string& reason);

enum class Outcome : uint8_t { Pending, Confirmed, Refused };

// A refusal that reads exactly like the one already in force before sending may be the old one,
// published before the vehicle handled this ARM; after this long (five status periods) it is
// this ARM's answer.
inline constexpr double kRepeatedRefusalGraceS = 0.5;

// Judges each vehicle status heard after a control was sent.
class Judge {
 public:
  // `before`: the latest status heard before sending, if any.
  Judge(Action action, std::optional<pf::msg::VehicleStatus> before);
  Outcome judge(const pf::msg::VehicleStatus& status, double since_sent_s) const;

 private:
  Action action_;
  std::optional<std::string> reason_before_;
};

// ARM goes to the controller too (IDLE/FAILSAFE -> FLYING). A controller whose reader matched
// after the ARM was sent never gets it, and an armed vehicle then flies on an idle controller, so
// `arm` also waits for the controller's status to say FLYING when a controller status is heard.
enum class ControllerAnswer : uint8_t { NotHeard, Flying, NotFlying };
ControllerAnswer controller_answer(const std::optional<pf::msg::ControllerStatus>& status);

// After the vehicle confirmed an ARM, how long to listen for a controller status before taking
// the vehicle's word alone (it is best effort, published with each position-loop update).
inline constexpr double kControllerGraceS = 1.0;

// How one arm / disarm / kill ended, and what it prints.
struct ControlReport {
  Action action = Action::Arm;
  uint32_t vehicle = 1;
  uint32_t domain = 0;
  double timeout_s = 5.0;
  bool sent = false;                             // the control was written at least once
  bool reader_matched = false;                   // some reader of pf/vehicle/control had matched when it was
  bool interrupted = false;                      // Ctrl-C / SIGTERM before an answer
  Outcome outcome = Outcome::Pending;            // Pending at the end: not confirmed in time
  std::optional<pf::msg::VehicleStatus> latest;  // the latest vehicle status heard
  // arm only: the controller's answer (NotHeard for disarm and kill) and its latest status.
  ControllerAnswer controller = ControllerAnswer::NotHeard;
  std::optional<pf::msg::ControllerStatus> controller_status;
};

int exit_code(const ControlReport& report);  // 0 confirmed (arm: and no controller left behind), else 1
std::string report_text(const ControlReport& report);
nlohmann::json report_json(const ControlReport& report);

std::string no_vehicle_text(uint32_t vehicle, uint32_t domain, double waited_s);

// One progress line of `arm --wait-ready` while the vehicle is not armable: what it says and
// what is missing, from the vehicle's fields and (if heard) the controller's.
std::string readiness_text(const pf::msg::VehicleStatus& vehicle,
                           const std::optional<pf::msg::ControllerStatus>& controller, double waited_s,
                           double limit_s);
nlohmann::json readiness_json(const pf::msg::VehicleStatus& vehicle,
                              const std::optional<pf::msg::ControllerStatus>& controller, double waited_s,
                              double limit_s);

nlohmann::json vehicle_json(const pf::msg::VehicleStatus& status);
nlohmann::json controller_json(const pf::msg::ControllerStatus& status);

// `status`: both statuses as a few indented lines, or one JSON object; either may be missing.
std::string status_text(uint32_t vehicle, const std::optional<pf::msg::VehicleStatus>& vehicle_status,
                        const std::optional<pf::msg::ControllerStatus>& controller_status);
nlohmann::json status_json(uint32_t vehicle, const std::optional<pf::msg::VehicleStatus>& vehicle_status,
                           const std::optional<pf::msg::ControllerStatus>& controller_status);
// What `status --watch` compares to decide that something worth a new print changed: states and
// reasons, not stamps or counters, which change with every sample.
std::string watch_key(const std::optional<pf::msg::VehicleStatus>& vehicle_status,
                      const std::optional<pf::msg::ControllerStatus>& controller_status);

}  // namespace pf::vehicle_ctl
