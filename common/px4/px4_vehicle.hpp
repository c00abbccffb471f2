#pragma once
// PX4 as a vehicle backend: the safety base (common/vehicle) decides what is applied; this class
// turns an applied command into PX4's normalised setpoint (airframe.hpp) and hands it to the
// bridge's sink, which publishes it only while the offboard supervisor allows. No DDS in here.
#include <functional>

#include "px4/airframe.hpp"
#include "px4/offboard_supervisor.hpp"
#include "vehicle/vehicle.hpp"

namespace pf::px4 {

class Px4Vehicle final : public vehicle::Vehicle {
 public:
  // `on_setpoint` runs for every applied command (with the base's lock held: it must not call
  // back into the vehicle); `on_cut` when the base cuts the motors (stale, DISARM, KILL).
  Px4Vehicle(const vehicle::SafetyConfig& safety, const QuadXAirframe& airframe,
             OffboardSupervisor& supervisor, std::function<void(const NormalisedSetpoint&)> on_setpoint,
             std::function<void()> on_cut);

 protected:
  void apply(const vehicle::ActuatorSetpoint& setpoint) override;
  void cut_motors() override;
  bool backend_armable(uint64_t now_ns, std::string* why) const override;

 private:
  QuadXAirframe airframe_;
  OffboardSupervisor& supervisor_;
  std::function<void(const NormalisedSetpoint&)> on_setpoint_;
  std::function<void()> on_cut_;
};

}  // namespace pf::px4
