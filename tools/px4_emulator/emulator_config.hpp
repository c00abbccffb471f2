#pragma once
// pf-px4-emulator's YAML configuration (tools/px4_emulator/px4_emulator.yaml documents every key).
#include <string>

#include "px4_emulator/commander.hpp"
#include "px4_emulator/px4_codec.hpp"
#include "px4_emulator/vehicle_sim.hpp"

namespace pf::px4emu {

struct EmulatorConfig {
  Release release = Release::V1_15;
  std::string ns;  // PX4's client namespace: topics rt/<ns>/fmu/...
  CommanderParams commander;
  VehicleSimConfig sim;
  double rate_hz = 500.0;
  double status_rate_hz = 10.0;
  double odometry_rate_hz = 0.0;  // 0: rate_hz
  double attitude_rate_hz = 50.0;
  double report_period_s = 0.5;
  double duration_s = 0.0;  // 0: until stopped
};

// Defaults, overlaid by the YAML file if `path` is not empty. Unknown keys and bad values throw
// config::ConfigError naming the file and the key.
EmulatorConfig load_emulator_config(const std::string& path);

}  // namespace pf::px4emu
