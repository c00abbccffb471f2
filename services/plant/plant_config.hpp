#pragma once
#include <string>
#include <vector>

#include "sim/loop_timing.hpp"
#include "sim/measurement.hpp"
#include "sim/quadrotor.hpp"
#include "support/clock_mode.hpp"

namespace pf::plant {

struct PlantConfig {
  service::ClockMode clock = service::ClockMode::Lockstep;
  std::string profile = "lab";  // the controller profile whose rates the plant steps at
  double attitude_rate_hz = 0.0;  // 0: the profile's
  double position_rate_hz = 0.0;  // 0: the profile's (only checks the schedule)
  uint32_t plant_substeps = 1;
  double duration_s = 25.0;  // lockstep: the run ends after this; realtime: 0 = until stopped
  sim::QuadrotorParams vehicle;
  sim::ActuatorLimits actuator_limits;
  sim::RigidBodyState initial;
  std::string noise = "none";  // IMU noise: none | paper
  uint64_t seed = 1;
  std::vector<std::string> lockstep_sensors = {"mocap", "setpoint"};
  std::vector<std::string> wait_for = {"pf-controller", "pf-mocap", "pf-setpoint"};
  std::vector<std::string> end_ack_from;  // lockstep peers that must confirm the end (the logger)
  // Lockstep: the plant never runs more than this many steps ahead of what the end_ack_from
  // peers acknowledged as recorded, so a recorder that falls behind slows the run instead of
  // losing samples once the DDS histories (1024 clocks, 4096 states) overflow. 0: no window.
  uint64_t recorder_window_steps = 128;
  double start_timeout_s = 60.0;
  double step_timeout_s = 20.0;       // lockstep: a peer silent this long is fatal
  double command_timeout_s = 0.25;    // realtime: older commands are replaced by zero thrust
};

// Defaults, overlaid by the YAML file if given. Refuses unknown keys with file and key path.
PlantConfig load_plant_config(const std::string& path);

}  // namespace pf::plant
