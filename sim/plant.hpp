#pragma once
// The simulated vehicle as one object, free of DDS: actuator saturation, the RK4 rigid body
// (sim/quadrotor.hpp) in substeps, a flat ground, and the divergence check. One class for the
// in-process loop (sim/closed_loop.cpp) and the plant service, so the two cannot drift apart.
//
// Ground model: the plane z = height_m, deliberately simple and deterministic.
//  - Resting: the vehicle stays exactly where it is (position and orientation kept, velocity and
//    omega_body zero; torques are ignored) as long as the world-z component of thrust,
//    (q * (0, 0, thrust)).z(), is <= m g. Once it exceeds m g the vehicle lifts off and that
//    substep is integrated from the resting state unchanged, so a take-off integrates exactly as
//    it would without a ground.
//  - Touchdown: an RK4 substep ending with z < height_m while moving down (velocity.z() < 0). Its
//    speed is -velocity.z() of the state at the end of that substep; then z = height_m,
//    velocity = 0, omega_body = 0 and the orientation is kept: no bounce, no tipping, no
//    friction. Penetration within a substep is not resolved, so the landing point is where that
//    substep ended.
//  - The initial state rests if z <= height_m + 1e-12 and its velocity is zero; a resting start
//    below the plane is lifted onto it and its omega_body zeroed.
//  - A start below the plane that moves up is not resting and flies up through it.
// With the ground disabled the plant is exactly saturate() followed by `substeps` rk4_step()s.
#include <cstdint>
#include <string>

#include "sim/quadrotor.hpp"

namespace pf::sim {

struct GroundConfig {
  bool enabled = true;
  double height_m = 0.0;  // world z of the plane [m]
};

struct PlantConfig {
  QuadrotorParams vehicle;
  ActuatorLimits limits;
  GroundConfig ground;
  uint32_t substeps = 1;
};

struct StepReport {
  bool touched_down = false;
  double touchdown_speed_mps = 0.0;  // of the last touchdown in this step, positive down
  bool lifted_off = false;
};

class Plant {
 public:
  // Throws std::invalid_argument if substeps is 0.
  Plant(const PlantConfig& config, const RigidBodyState& initial);

  // Holds `input` (after saturate() with config.limits) over dt [s], integrated with `substeps`
  // RK4 steps of dt/substeps. Divergence (sim::divergence_reason, checked after the step, and
  // also on the state that reached the ground before a touchdown resets it) is not an exception:
  // it shows in diverged()/divergence_reason(), and from then on step() does nothing.
  StepReport step(const ActuatorInput& input, double dt);

  const RigidBodyState& state() const { return state_; }
  // The saturated input of the last step; zero before the first.
  const ActuatorInput& applied() const { return applied_; }
  bool on_ground() const { return on_ground_; }
  bool diverged() const { return !divergence_reason_.empty(); }
  const std::string& divergence_reason() const { return divergence_reason_; }
  // Touchdowns so far and their vertical speeds [m/s, positive down]; 0 if none.
  uint64_t touchdowns() const { return touchdowns_; }
  double last_touchdown_speed_mps() const { return last_touchdown_speed_mps_; }
  double max_touchdown_speed_mps() const { return max_touchdown_speed_mps_; }
  const PlantConfig& config() const { return config_; }

 private:
  PlantConfig config_;
  RigidBodyState state_;
  ActuatorInput applied_;
  bool on_ground_ = false;
  std::string divergence_reason_;
  uint64_t touchdowns_ = 0;
  double last_touchdown_speed_mps_ = 0.0;
  double max_touchdown_speed_mps_ = 0.0;
};

}  // namespace pf::sim
