#include "mission/mission.hpp"

#include <cmath>
#include <numbers>

#include "config/data_path.hpp"

namespace pf::mission {
namespace {

constexpr double kMaxCoordinate = 1000.0;  // [m]: beyond this a mission file is surely wrong
constexpr double kMaxSpeed = 50.0;         // [m/s]

Mission parse(const config::Node& root) {
  using config::Range;
  root.require_keys_within({"name", "description", "duration_s", "waypoints"});
  Mission m;
  root.read("name", m.name);
  root.read("duration_s", m.duration_s, {0.0, 86400.0, true});
  const config::Node list = root.child("waypoints");
  if (!list.is_sequence() || list.size() == 0) list.fail("expected a non-empty list of waypoints");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const config::Node w = list.at(i);
    w.require_keys_within({"t", "position", "velocity", "yaw_deg"});
    Waypoint wp;
    const double t = w.child("t").as_double({0.0, 86400.0});
    wp.t_ns = static_cast<uint64_t>(std::llround(t * 1e9));
    wp.reference.position = w.child("position").as_vector3({-kMaxCoordinate, kMaxCoordinate});
    w.read("velocity", wp.reference.velocity, {-kMaxSpeed, kMaxSpeed});
    double yaw_deg = 0.0;
    w.read("yaw_deg", yaw_deg, {-360.0, 360.0});
    wp.reference.yaw = yaw_deg * std::numbers::pi / 180.0;
    if (!m.waypoints.empty() && wp.t_ns <= m.waypoints.back().t_ns) {
      w.fail("t must be later than the previous waypoint's t");
    }
    m.waypoints.push_back(wp);
  }
  if (m.duration_s == 0.0) m.duration_s = static_cast<double>(m.waypoints.back().t_ns) * 1e-9;
  return m;
}

}  // namespace

std::size_t Mission::index_at(uint64_t t_ns) const {
  std::size_t index = 0;
  for (std::size_t i = 1; i < waypoints.size() && waypoints[i].t_ns <= t_ns; ++i) index = i;
  return index;
}

Mission parse_mission(const std::string& yaml_text, const std::string& file_label) {
  return parse(config::Node::parse_string(yaml_text, file_label));
}

Mission load_mission_file(const std::string& path) { return parse(config::Node::load_file(path)); }

Mission load_mission(const std::string& name_or_path) {
  return load_mission_file(config::resolve_named_file(name_or_path, "common/mission/missions").string());
}

}  // namespace pf::mission
