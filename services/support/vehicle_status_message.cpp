#include "support/vehicle_status_message.hpp"

namespace pf::service {

pf::msg::VehicleStatus to_status_message(const vehicle::VehicleStatus& s, uint32_t vehicle_id,
                                         uint64_t stamp_ns) {
  pf::msg::VehicleStatus m;
  m.vehicle_id(vehicle_id);
  m.stamp_ns(stamp_ns);
  m.arming(static_cast<uint8_t>(s.arming));
  m.motors_on(s.motors_on);
  m.command_fresh(s.command_fresh);
  m.commands_late(s.commands_late);
  m.armable(s.armable);
  m.commands_accepted(s.commands_accepted);
  m.commands_refused(s.commands_refused);
  m.commands_clamped(s.commands_clamped);
  m.deadline_misses(s.deadline_misses);
  m.stale_cuts(s.stale_cuts);
  // Cut to the IDL bounds: a longer string would make the whole sample fail to serialise.
  m.last_control_sender(s.last_control_sender.substr(0, 64));
  m.reason(s.reason.substr(0, 160));
  m.not_armable(s.not_armable.substr(0, 160));
  return m;
}

}  // namespace pf::service
