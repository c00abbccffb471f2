#pragma once
// The part of PX4's commander an offboard thrust/torque client meets, free of DDS and of any
// clock but the one passed in (CLOCK_REALTIME µs in the emulator), so every rule is unit-tested:
//  - offboard is available while an OffboardControlMode with a true flag was received less than
//    COM_OF_LOSS_T ago (judged by receive time);
//  - VehicleCommand DO_SET_MODE, COMPONENT_ARM_DISARM, NAV_LAND, DO_FLIGHTTERMINATION,
//    SET_NAV_STATE, each answered with an ack;
//  - thrust/torque setpoints are held (zero-order, no freshness check) only while armed in
//    OFFBOARD with thrust_and_torque (1.14: actuator) as the effective control mode;
//  - offboard loss while in OFFBOARD: failsafe action; auto-disarm after landing (COM_DISARM_LAND)
//    and when never taking off (COM_DISARM_PRFLT).
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "px4_emulator/px4_codec.hpp"

namespace pf::px4emu {

namespace nav {
inline constexpr std::uint8_t kPosctl = 2;
inline constexpr std::uint8_t kAutoLoiter = 4;
inline constexpr std::uint8_t kDescend = 12;
inline constexpr std::uint8_t kTermination = 13;
inline constexpr std::uint8_t kOffboard = 14;
inline constexpr std::uint8_t kAutoLand = 18;
}  // namespace nav
std::string nav_state_name(std::uint8_t nav_state);

namespace cmd {
inline constexpr std::uint32_t kNavLand = 21;
inline constexpr std::uint32_t kDoSetMode = 176;
inline constexpr std::uint32_t kDoFlightTermination = 185;
inline constexpr std::uint32_t kComponentArmDisarm = 400;
inline constexpr std::uint32_t kSetNavState = 100001;
inline constexpr float kForceDisarmMagic = 21196.0f;
}  // namespace cmd

namespace result {
inline constexpr std::uint8_t kAccepted = 0;
inline constexpr std::uint8_t kTemporarilyRejected = 1;
inline constexpr std::uint8_t kDenied = 2;
inline constexpr std::uint8_t kUnsupported = 3;
}  // namespace result
std::string result_name(std::uint8_t result);

inline constexpr std::uint8_t kArmingDisarmed = 1;
inline constexpr std::uint8_t kArmingArmed = 2;

namespace reason {  // VehicleStatus ARM_DISARM_REASON_*
inline constexpr std::uint8_t kCommandInternal = 3;
inline constexpr std::uint8_t kCommandExternal = 4;
inline constexpr std::uint8_t kAutoDisarmLand = 7;
inline constexpr std::uint8_t kAutoDisarmPreflight = 8;
}  // namespace reason

// What PX4 does when the offboard signal is lost in OFFBOARD (a subset of COM_OBL_RC_ACT).
enum class FailsafeAction { Land, Hold, Descend, Terminate, Disarm };
std::optional<FailsafeAction> parse_failsafe_action(const std::string& text);
std::string to_string(FailsafeAction a);

struct CommanderParams {
  double com_of_loss_t_s = 1.0;      // COM_OF_LOSS_T
  double com_disarm_land_s = 2.0;    // COM_DISARM_LAND; <= 0: never
  double com_disarm_prflt_s = 10.0;  // COM_DISARM_PRFLT; <= 0: never
  FailsafeAction failsafe_action = FailsafeAction::Land;
  std::uint8_t system_id = 1;
  std::uint8_t component_id = 1;
  std::uint8_t boot_nav_state = nav::kPosctl;
};

// What the motors do now.
enum class Behaviour {
  MotorsOff,  // disarmed or terminated
  Offboard,   // the held thrust/torque setpoints
  Land,       // level, hold horizontal position, descend
  Descend,    // level, descend (no position hold)
  Hold,       // level, hold position and altitude
};
std::string to_string(Behaviour b);

struct OffboardEntry {
  std::uint64_t time_us = 0;
  std::string via;
};
struct OffboardExit {
  std::uint64_t time_us = 0;
  double heartbeat_age_s = 0.0;  // since the last heartbeat with a true flag; -1: none ever
  std::string reason;
  std::uint8_t to_nav_state = 0;
};
struct ArmingChange {
  std::uint64_t time_us = 0;
  bool armed = false;
  std::uint8_t reason = 0;
  std::string why;
};
struct CommandRecord {
  std::uint64_t time_us = 0;
  std::uint32_t command = 0;
  float param1 = 0, param2 = 0;
  std::uint8_t result = 0;
  std::string note;
};

struct SetpointCounts {
  std::uint64_t received = 0;
  std::uint64_t applied = 0;
  std::uint64_t ignored_not_offboard_armed = 0;
  std::uint64_t ignored_control_mode = 0;  // armed in OFFBOARD, but the flags do not select thrust_and_torque
};

struct CommanderStats {
  std::uint64_t heartbeats = 0;
  std::uint64_t heartbeats_without_flag = 0;
  SetpointCounts thrust, torque;
  std::optional<std::uint64_t> first_ignored_setpoint_us;
  std::uint64_t commands = 0;
  std::uint64_t commands_other_target = 0;  // not for this system/component: no ack, as PX4
  std::map<std::uint32_t, std::map<std::uint8_t, std::uint64_t>>
      command_results;                     // command -> result -> count
  std::vector<CommandRecord> command_log;  // the last kLogCap
  std::vector<OffboardEntry> offboard_entries;
  std::vector<OffboardExit> offboard_exits;
  std::vector<ArmingChange> arming_changes;
  static constexpr std::size_t kLogCap = 200;
};

class Commander {
 public:
  enum class SetpointUse { Applied, NotOffboardArmed, ControlMode };

  explicit Commander(const CommanderParams& params);

  void on_offboard_control_mode(const OffboardControlMode& m, std::uint64_t now_us);
  SetpointUse on_thrust_setpoint(const Eigen::Vector3d& xyz, std::uint64_t now_us);
  SetpointUse on_torque_setpoint(const Eigen::Vector3d& xyz, std::uint64_t now_us);
  // nullopt: addressed to another system or component, so no ack (PX4 ignores it).
  std::optional<VehicleCommandAck> on_command(const VehicleCommand& c, std::uint64_t now_us);
  // Once per physics step: heartbeat loss, the land timers. `landed` as the land detector says.
  void tick(std::uint64_t now_us, bool landed);

  bool offboard_available(std::uint64_t now_us) const;
  // Seconds since the last heartbeat with a true flag; negative if there never was one.
  double heartbeat_age_s(std::uint64_t now_us) const;
  Behaviour behaviour() const;
  const Eigen::Vector3d& thrust_setpoint() const { return thrust_; }
  const Eigen::Vector3d& torque_setpoint() const { return torque_; }

  bool armed() const { return arming_state_ == kArmingArmed; }
  std::uint8_t arming_state() const { return arming_state_; }
  std::uint8_t nav_state() const { return nav_state_; }
  std::uint8_t nav_state_user_intention() const { return user_intention_; }
  bool failsafe() const { return failsafe_; }
  bool landed() const { return landed_; }
  std::uint64_t armed_time_us() const { return armed_time_us_; }
  std::uint64_t takeoff_time_us() const { return takeoff_time_us_; }
  std::uint64_t nav_state_timestamp_us() const { return nav_state_timestamp_us_; }
  std::uint8_t latest_arming_reason() const { return latest_arming_reason_; }
  std::uint8_t latest_disarming_reason() const { return latest_disarming_reason_; }
  // Bumped on every change of arming_state, nav_state or failsafe (the status goes out at once).
  std::uint64_t version() const { return version_; }
  // Heartbeat stamp minus receive time of the last heartbeat [µs] (how far the sender's clock is off).
  std::int64_t last_heartbeat_stamp_offset_us() const { return heartbeat_stamp_offset_us_; }
  const CommanderStats& stats() const { return stats_; }
  const CommanderParams& params() const { return params_; }

 private:
  SetpointUse on_setpoint(Eigen::Vector3d& held, SetpointCounts& counts, const Eigen::Vector3d& xyz,
                          std::uint64_t now_us);
  bool thrust_torque_mode() const;
  std::uint8_t handle(const VehicleCommand& c, std::uint64_t now_us, std::string* note);
  std::uint8_t request_nav_state(std::uint8_t target, const std::string& via, std::uint64_t now_us,
                                 std::string* note);
  void set_nav_state(std::uint8_t nav_state, std::uint64_t now_us, const std::string& why);
  void arm(std::uint64_t now_us, std::uint8_t reason, const std::string& why);
  void disarm(std::uint64_t now_us, std::uint8_t reason, const std::string& why);
  void set_failsafe(bool on);
  void apply_failsafe(std::uint64_t now_us, double age_s);

  CommanderParams params_;
  std::uint8_t arming_state_ = kArmingDisarmed;
  std::uint8_t nav_state_;
  std::uint8_t user_intention_;
  bool failsafe_ = false;
  bool landed_ = true;
  bool taken_off_since_arming_ = false;
  std::optional<std::uint64_t> landed_since_us_;
  std::uint64_t armed_time_us_ = 0, takeoff_time_us_ = 0, nav_state_timestamp_us_ = 0;
  std::uint8_t latest_arming_reason_ = 0, latest_disarming_reason_ = 0;
  std::optional<std::uint64_t> last_flagged_heartbeat_us_;
  OffboardControlMode last_flagged_heartbeat_;
  std::int64_t heartbeat_stamp_offset_us_ = 0;
  Eigen::Vector3d thrust_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_ = Eigen::Vector3d::Zero();
  std::uint64_t version_ = 0;
  CommanderStats stats_;
};

}  // namespace pf::px4emu
