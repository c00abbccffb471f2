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
  // fixed_string cuts each to its IDL bound, in place: no substr, which would allocate on the
  // vehicle's loop for every reason longer than the small-string buffer.
  m.last_control_sender(s.last_control_sender);
  m.reason(s.reason);
  m.not_armable(s.not_armable);
  return m;
}

}  // namespace pf::service
