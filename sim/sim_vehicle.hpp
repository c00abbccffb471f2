#pragma once
// The simulator as a vehicle backend: the safety base (common/vehicle) in front of sim::Plant.
// The base decides what reaches the plant; this class only holds the last setpoint (zero-order
// hold) and integrates it.
#include <mutex>

#include "sim/plant.hpp"
#include "vehicle/vehicle.hpp"

namespace pf::sim {

class SimVehicle final : public vehicle::Vehicle {
 public:
  SimVehicle(const vehicle::SafetyConfig& safety, const PlantConfig& plant, const RigidBodyState& initial);
  // Integrates the held setpoint over dt (the vehicle loop's thread only).
  StepReport step(double dt);
  const Plant& plant() const { return plant_; }
  ActuatorInput held() const;

 protected:
  void apply(const vehicle::ActuatorSetpoint& setpoint) override;
  void cut_motors() override;

 private:
  Plant plant_;
  mutable std::mutex held_mutex_;  // apply()/cut_motors() may run on a DDS thread
  ActuatorInput held_;
};

}  // namespace pf::sim
