#pragma once
// The vehicle base's status as the pf/vehicle/status message, one mapping for every vehicle shell
// (pf-plant, pf-px4-bridge).
#include <cstdint>

#include "passiflight.h"
#include "vehicle/vehicle.hpp"

namespace pf::service {

pf::msg::VehicleStatus to_status_message(const vehicle::VehicleStatus& status, uint32_t vehicle_id,
                                         uint64_t stamp_ns);

}  // namespace pf::service
