#pragma once
// The whole sampled-data loop in one process: plant, sensors, PBC, zero-order hold. Its order of
// operations per step is the contract the distributed stack follows in lockstep:
//   truth(k) -> [position due] mocap measurement, set-point at t_k, position loop
//            -> IMU measurement -> attitude loop -> command held over [t_k, t_k+1) -> plant step.
#include <functional>
#include <string>

#include "control/pbc_controller.hpp"
#include "mission/mission.hpp"
#include "sim/flight_metrics.hpp"
#include "sim/loop_timing.hpp"
#include "sim/measurement.hpp"
#include "sim/plant.hpp"
#include "sim/quadrotor.hpp"

namespace pf::sim {

struct ClosedLoopConfig {
  control::ControllerProfile profile;
  LoopTiming timing;
  NoiseConfig noise;
  uint64_t seed = 1;
  double duration_s = 25.0;
  QuadrotorParams vehicle;
  ActuatorLimits actuator_limits;
  GroundConfig ground;
  RigidBodyState initial;
};

struct StepRecord {
  uint64_t step = 0;
  double t = 0.0;
  RigidBodyState truth;
  bool position_updated = false;
  PoseMeasurement pose;                   // latest measurement used by the position loop
  control::Reference reference;           // set-point in force at t
  control::PositionLoopOutput position;   // latest position-loop output
  control::AttitudeLoopOutput command;    // command computed at t
};

struct ClosedLoopResult {
  bool diverged = false;
  std::string divergence_reason;
  double divergence_time_s = 0.0;
  uint64_t steps = 0;
  FlightSummary summary;
  RigidBodyState final_state;
  uint64_t touchdowns = 0;
  double max_touchdown_speed_mps = 0.0;  // vertical, positive down; 0 if it never landed
};

ClosedLoopResult run_closed_loop(const ClosedLoopConfig& config, const mission::Mission& mission,
                                 const std::function<void(const StepRecord&)>& on_step = {});

}  // namespace pf::sim
