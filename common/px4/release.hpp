#pragma once
// What changes between PX4 firmware lines, as data: the DDS topic name of each uORB topic (the
// `_vN` suffix of versioned messages from 1.16 on) and the XCDR1 body size of each message.
// A new line is a row in release.cpp (plus its idl/px4/<dir>/ for the layouts the bridge is built
// with); the bridge checks every received sample's size against its row.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pf::px4 {

struct Release {
  std::string name;     // "v1.15"
  std::string idl_dir;  // idl/px4/<dir> holding its layouts, "" if none is written yet
  std::map<std::string, std::string> topic_leaf;  // uORB name -> DDS leaf name (suffix included)
  std::map<std::string, uint32_t> body_bytes;     // message type -> XCDR1 body size [bytes]
};

inline constexpr const char* kDefaultRelease = "v1.15";

// Throws std::invalid_argument naming the known releases.
const Release& find_release(const std::string& name);
std::vector<std::string> release_names();

enum class Direction { In, Out };  // /fmu/in (to PX4), /fmu/out (from PX4)
// "rt/[ns/]fmu/in|out/<leaf>": the ROS 2 mangling PX4's client writes itself.
std::string wire_topic(const Release& release, const std::string& ns, Direction direction,
                       const std::string& uorb_name);
// "px4_msgs::msg::dds_::<Type>_"
std::string wire_type(const std::string& type);

// A reader's payload carries RTPS padding up to a multiple of 4 after the body.
inline bool body_size_fits(uint32_t received, uint32_t expected) {
  return received >= expected && received <= ((expected + 3u) & ~3u);
}

}  // namespace pf::px4
