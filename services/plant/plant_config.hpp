#pragma once
#include <string>
#include <vector>

#include "sim/loop_timing.hpp"
#include "sim/measurement.hpp"
#include "sim/plant.hpp"
#include "sim/quadrotor.hpp"
#include "support/clock_mode.hpp"
#include "vehicle/vehicle.hpp"

namespace pf::plant {

struct PlantConfig {
  service::ClockMode clock = service::ClockMode::Lockstep;
  std::string profile = "lab";    // the controller profile whose rates the plant steps at
  double attitude_rate_hz = 0.0;  // 0: the profile's
  double position_rate_hz = 0.0;  // 0: the profile's (only checks the schedule)
  uint32_t plant_substeps = 1;
  double duration_s = 25.0;  // lockstep: the run ends after this; realtime: 0 = until stopped
  sim::QuadrotorParams vehicle;
  sim::ActuatorLimits actuator_limits;  // the motors' envelope; also the vehicle base's clamp
  sim::GroundConfig ground;
  // The vehicle base's command checks (common/vehicle). Its limits follow actuator_limits.
  vehicle::SafetyConfig safety;
  double status_period_s = 0.1;  // pf/vehicle/status at least this often (vehicle time), and on every change
  sim::RigidBodyState initial;
  std::string noise = "none";  // IMU noise: none | paper
  uint64_t seed = 1;
  std::vector<std::string> lockstep_sensors = {"mocap", "setpoint"};
  // Lockstep: a step at which no sensor can publish (by the lookahead in its last ack) gets no
  // sensing round; off, every step gets one (for comparison in benchmarks).
  bool lookahead = true;
  std::vector<std::string> wait_for = {"pf-controller", "pf-mocap", "pf-setpoint"};
  // Realtime: the nodes that must be READY before the first step (realtime.wait_for, or
  // --wait-for in realtime); by default none: a vehicle does not wait for its ground station.
  std::vector<std::string> realtime_wait_for;
  std::vector<std::string> end_ack_from;  // lockstep peers that must confirm the end (the logger)
  // Lockstep: the plant never runs more than this many steps ahead of what the end_ack_from
  // peers acknowledged as recorded, so a recorder that falls behind slows the run instead of
  // losing samples once the DDS histories (1024 clocks, 4096 states) overflow. 0: no window.
  uint64_t recorder_window_steps = 128;
  double start_timeout_s = 60.0;
  double step_timeout_s = 20.0;  // lockstep: a peer silent this long is fatal
  // Lockstep: the plant arms its vehicle itself at the first step whose command says the
  // controller is ready (step 0 in an unfaulted run), so flights stay deterministic.
  bool arm_at_start = true;
  std::string fault;  // --fault imu-stop@SECONDS (lockstep tests)
};

// Defaults, overlaid by the YAML file if given. Refuses unknown keys with file and key path.
PlantConfig load_plant_config(const std::string& path);
// Why a lockstep sensor list cannot be used ("" when it can): the names are the sensors' ack names.
std::string sensor_names_problem(const std::vector<std::string>& names);

}  // namespace pf::plant
