#include "px4/release.hpp"

#include <stdexcept>

#include "px4/px4_constants.hpp"

namespace pf::px4 {

namespace {

// Sizes measured with fastddsgen-generated code of each px4_msgs branch (BRIDGES.md 1.4);
// topic suffixes from MESSAGE_VERSION in each branch (BRIDGES.md 1.2).
std::vector<Release> make_releases() {
  std::vector<Release> rows;
  const std::map<std::string, std::string> unversioned = {
      {"offboard_control_mode", "offboard_control_mode"},
      {"vehicle_thrust_setpoint", "vehicle_thrust_setpoint"},
      {"vehicle_torque_setpoint", "vehicle_torque_setpoint"},
      {"vehicle_command", "vehicle_command"},
      {"vehicle_command_ack", "vehicle_command_ack"},
      {"vehicle_status", "vehicle_status"},
      {"vehicle_odometry", "vehicle_odometry"},
      {"vehicle_visual_odometry", "vehicle_visual_odometry"},
      {"vehicle_attitude", "vehicle_attitude"},
      {"vehicle_angular_velocity", "vehicle_angular_velocity"}};
  rows.push_back({"v1.14",
                  "",
                  unversioned,
                  {{"OffboardControlMode", 14},
                   {"VehicleThrustSetpoint", 28},
                   {"VehicleTorqueSetpoint", 28},
                   {"VehicleCommand", 54},
                   {"VehicleCommandAck", 23},
                   {"VehicleStatus", 71},
                   {"VehicleOdometry", 114},
                   {"VehicleAttitude", 49},
                   {"VehicleAngularVelocity", 40}}});
  rows.push_back({"v1.15",
                  "v1_15",
                  unversioned,
                  {{"OffboardControlMode", 15},
                   {"VehicleThrustSetpoint", 28},
                   {"VehicleTorqueSetpoint", 28},
                   {"VehicleCommand", 56},
                   {"VehicleCommandAck", 25},
                   {"VehicleStatus", 82},
                   {"VehicleOdometry", 114},
                   {"VehicleAttitude", 49},
                   {"VehicleAngularVelocity", 40}}});
  auto v116 = rows.back();
  v116.name = "v1.16";
  v116.idl_dir = "";
  v116.topic_leaf["vehicle_status"] = "vehicle_status_v1";
  v116.body_bytes["VehicleStatus"] = 80;
  rows.push_back(v116);
  return rows;
}

const std::vector<Release>& releases() {
  static const std::vector<Release> rows = make_releases();
  return rows;
}

}  // namespace

std::vector<std::string> release_names() {
  std::vector<std::string> out;
  for (const auto& r : releases()) out.push_back(r.name);
  return out;
}

const Release& find_release(const std::string& name) {
  for (const auto& r : releases())
    if (r.name == name) return r;
  std::string known;
  for (const auto& n : release_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown PX4 release '" + name + "' (known: " + known + ")");
}

std::string wire_topic(const Release& release, const std::string& ns, Direction direction,
                       const std::string& uorb_name) {
  const auto it = release.topic_leaf.find(uorb_name);
  if (it == release.topic_leaf.end())
    throw std::invalid_argument("PX4 release " + release.name + " has no topic '" + uorb_name + "'");
  std::string topic = "rt/";
  if (!ns.empty()) topic += ns + "/";
  topic += direction == Direction::In ? "fmu/in/" : "fmu/out/";
  return topic + it->second;
}

std::string wire_type(const std::string& type) { return "px4_msgs::msg::dds_::" + type + "_"; }

const char* nav_state_name(uint8_t nav_state) {
  switch (nav_state) {
    case 0:
      return "MANUAL";
    case 1:
      return "ALTCTL";
    case 2:
      return "POSCTL";
    case 3:
      return "AUTO_MISSION";
    case kNavStateAutoLoiter:
      return "AUTO_LOITER";
    case 5:
      return "AUTO_RTL";
    case 10:
      return "ACRO";
    case 12:
      return "DESCEND";
    case kNavStateTermination:
      return "TERMINATION";
    case kNavStateOffboard:
      return "OFFBOARD";
    case 15:
      return "STAB";
    case 17:
      return "AUTO_TAKEOFF";
    case kNavStateAutoLand:
      return "AUTO_LAND";
    default:
      return "other";
  }
}

const char* ack_result_name(uint8_t result) {
  switch (result) {
    case kResultAccepted:
      return "ACCEPTED";
    case kResultTemporarilyRejected:
      return "TEMPORARILY_REJECTED";
    case kResultDenied:
      return "DENIED";
    case kResultUnsupported:
      return "UNSUPPORTED";
    case kResultFailed:
      return "FAILED";
    case kResultInProgress:
      return "IN_PROGRESS";
    case kResultCancelled:
      return "CANCELLED";
    default:
      return "unknown result";
  }
}

const char* command_name(uint32_t command) {
  switch (command) {
    case kCmdNavLand:
      return "NAV_LAND";
    case kCmdDoSetMode:
      return "DO_SET_MODE";
    case kCmdDoFlightTermination:
      return "DO_FLIGHTTERMINATION";
    case kCmdComponentArmDisarm:
      return "COMPONENT_ARM_DISARM";
    case kCmdSetNavState:
      return "SET_NAV_STATE";
    default:
      return "command";
  }
}

}  // namespace pf::px4
