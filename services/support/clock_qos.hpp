#pragma once
// What a clock world means for DDS: its QoS family and its participant profile (shared memory in
// lockstep, UDPv4 127.0.0.1 in realtime; why in dds::participant_profile_for).
#include "dds/participant.hpp"
#include "support/clock_mode.hpp"

namespace pf::service {

inline dds::QosSet qos_set(ClockMode mode) {
  return mode == ClockMode::Realtime ? dds::QosSet::Realtime : dds::QosSet::Lockstep;
}

inline const char* participant_profile(ClockMode mode) { return dds::participant_profile_for(qos_set(mode)); }

}  // namespace pf::service
