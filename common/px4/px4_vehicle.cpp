#include "px4/px4_vehicle.hpp"

namespace pf::px4 {

Px4Vehicle::Px4Vehicle(const vehicle::SafetyConfig& safety, const QuadXAirframe& airframe,
                       OffboardSupervisor& supervisor,
                       std::function<void(const NormalisedSetpoint&)> on_setpoint,
                       std::function<void()> on_cut)
    : Vehicle(safety),
      airframe_(airframe),
      supervisor_(supervisor),
      on_setpoint_(std::move(on_setpoint)),
      on_cut_(std::move(on_cut)) {}

void Px4Vehicle::apply(const vehicle::ActuatorSetpoint& setpoint) {
  if (on_setpoint_) on_setpoint_(normalise(airframe_, setpoint.thrust, setpoint.torque_body));
}

void Px4Vehicle::cut_motors() {
  if (on_cut_) on_cut_();
}

bool Px4Vehicle::backend_armable(uint64_t now_ns, std::string* why) const {
  return supervisor_.px4_ready(now_ns, why);
}

}  // namespace pf::px4
