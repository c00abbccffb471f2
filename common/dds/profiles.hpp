#pragma once

#include <string>

namespace pf::dds {

// Participant profile every passiflight participant uses unless told otherwise:
// discovery over UDPv4 127.0.0.1 (unicast only), user data over shared memory.
inline constexpr const char* kDefaultParticipantProfile = "pf_shm";
// Same discovery, user data over UDPv4 127.0.0.1: every realtime process (participant_profile_for)
// and packet captures on lo.
inline constexpr const char* kUdpParticipantProfile = "pf_udp";

// Path of the project's profile file: $PF_DDS_PROFILES if set, else the file in the source tree
// (baked in at build time).
std::string profiles_path();

// Loads the project profile file exactly once per process; later calls only re-check the
// environment. Throws DdsError when ROS_DISCOVERY_SERVER or FASTDDS_ENVIRONMENT_FILE is set
// (they silently turn SIMPLE participants into discovery-server clients), when the file is
// missing or does not parse, or when it lacks the default participant profile.
void ensure_profiles_loaded();

}  // namespace pf::dds
