#pragma once
// pf-px4-bridge's configuration (services/px4_bridge/px4_bridge.yaml documents every key).
#include <string>

#include "px4/airframe.hpp"
#include "px4/offboard_supervisor.hpp"
#include "vehicle/vehicle.hpp"

namespace pf::px4_bridge {

struct BridgeConfig {
  std::string release = "v1.15";
  std::string ns;               // PX4's DDS namespace ("" or e.g. "uav_1")
  px4::QuadXAirframe airframe;  // required: no default can be right for a real vehicle
  double mass_kg = 0.4306;      // for the hover check only
  double gravity = 9.81;
  uint8_t target_system = 1;
  uint8_t target_component = 1;
  uint8_t source_system = 1;
  uint16_t source_component = 1;
  px4::SupervisorConfig offboard;
  double heartbeat_rate_hz = 20.0;
  bool visual_odometry = true;
  double visual_odometry_rate_hz = 50.0;
  double loop_rate_hz = 200.0;
  double status_period_s = 0.1;
  vehicle::SafetyConfig safety;
};

// Throws config::ConfigError naming the file and the key; an empty path is refused too, because
// the airframe constants have no safe default.
BridgeConfig load_bridge_config(const std::string& path);

}  // namespace pf::px4_bridge
