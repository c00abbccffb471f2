#include "sim/sim_vehicle.hpp"

namespace pf::sim {

SimVehicle::SimVehicle(const vehicle::SafetyConfig& safety, const PlantConfig& plant,
                       const RigidBodyState& initial)
    : Vehicle(safety), plant_(plant, initial) {}

StepReport SimVehicle::step(double dt) { return plant_.step(held(), dt); }

ActuatorInput SimVehicle::held() const {
  std::lock_guard lock(held_mutex_);
  return held_;
}

void SimVehicle::apply(const vehicle::ActuatorSetpoint& s) {
  std::lock_guard lock(held_mutex_);
  held_ = {s.thrust, s.torque_body};
}

void SimVehicle::cut_motors() {
  std::lock_guard lock(held_mutex_);
  held_ = {};
}

}  // namespace pf::sim
