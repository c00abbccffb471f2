#pragma once
// A mission: time-stamped waypoints, each holding from its time until the next one's.
#include <cstdint>
#include <string>
#include <vector>

#include "control/pbc_controller.hpp"

namespace pf::mission {

struct Waypoint {
  uint64_t t_ns = 0;  // time from mission start at which this set-point takes effect
  control::Reference reference;
};

struct Mission {
  std::string name;
  double duration_s = 0.0;  // how long a flight of this mission lasts
  std::vector<Waypoint> waypoints;

  // Index of the waypoint in force at t_ns (the last one with t <= t_ns); the first before it.
  std::size_t index_at(uint64_t t_ns) const;
  const control::Reference& reference_at(uint64_t t_ns) const { return waypoints[index_at(t_ns)].reference; }
  const control::Reference& final_reference() const { return waypoints.back().reference; }
};

// Refuses, with file, key path and reason: unknown keys, non-finite or out-of-range numbers,
// times that do not increase, an empty list.
Mission load_mission_file(const std::string& path);
Mission parse_mission(const std::string& yaml_text, const std::string& file_label);
// "square" or a path.
Mission load_mission(const std::string& name_or_path);

}  // namespace pf::mission
