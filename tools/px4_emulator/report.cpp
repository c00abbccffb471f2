#include "px4_emulator/report.hpp"

#include <cmath>

namespace pf::px4emu {

void RateMeter::add(std::uint64_t t_us) {
  times_.push_back(t_us);
  while (!times_.empty() && times_.front() + window_us_ < t_us) times_.pop_front();
}

double RateMeter::rate_hz(std::uint64_t now_us) const {
  // Count within the window ending now, over the span those samples cover, so a stream that
  // stopped reads 0 after a window and a fresh one is not diluted by the window's empty start.
  std::size_t n = 0;
  std::uint64_t first = 0, last = 0;
  for (std::uint64_t t : times_) {
    if (t + window_us_ < now_us) continue;
    if (n == 0) first = t;
    last = t;
    ++n;
  }
  if (n < 2 || last <= first) return 0.0;
  return static_cast<double>(n - 1) / (static_cast<double>(last - first) * 1e-6);
}

std::string visual_odometry_problem(const VehicleOdometry& m) {
  if (m.pose_frame != 1 && m.pose_frame != 2) return "pose_frame not NED(1) or FRD(2)";
  if (m.velocity_frame < 1 || m.velocity_frame > 3) return "velocity_frame unknown";
  for (float v : m.position)
    if (!std::isfinite(v)) return "position not finite";
  double norm2 = 0;
  for (float v : m.q) {
    if (!std::isfinite(v)) return "q not finite";
    if (std::abs(v) > 1.0f + 1e-5f) return "q element beyond 1";
    norm2 += static_cast<double>(v) * v;
  }
  if (std::abs(std::sqrt(norm2) - 1.0) > 1e-5) return "q not unit";
  if (m.timestamp_sample == 0) return "timestamp_sample 0";
  return {};
}

namespace {
nlohmann::json setpoints_json(const SetpointCounts& s) {
  return {{"received", s.received},
          {"applied", s.applied},
          {"ignored_not_offboard_armed", s.ignored_not_offboard_armed},
          {"ignored_control_mode", s.ignored_control_mode}};
}
}  // namespace

nlohmann::json commander_json(const Commander& c, std::uint64_t now_us) {
  const CommanderStats& st = c.stats();
  nlohmann::json j;
  j["nav_state"] = c.nav_state();
  j["nav_state_name"] = nav_state_name(c.nav_state());
  j["nav_state_user_intention"] = c.nav_state_user_intention();
  j["arming_state"] = c.arming_state();
  j["armed"] = c.armed();
  j["failsafe"] = c.failsafe();
  j["landed"] = c.landed();
  j["behaviour"] = to_string(c.behaviour());
  j["offboard_available"] = c.offboard_available(now_us);
  j["heartbeat_age_s"] = c.heartbeat_age_s(now_us);
  j["heartbeats"] = {{"received", st.heartbeats},
                     {"without_flag", st.heartbeats_without_flag},
                     {"last_stamp_offset_us", c.last_heartbeat_stamp_offset_us()}};
  nlohmann::json sp;
  sp["thrust"] = setpoints_json(st.thrust);
  sp["torque"] = setpoints_json(st.torque);
  sp["received"] = st.thrust.received + st.torque.received;
  sp["applied"] = st.thrust.applied + st.torque.applied;
  sp["ignored_not_offboard_armed"] =
      st.thrust.ignored_not_offboard_armed + st.torque.ignored_not_offboard_armed;
  sp["ignored_control_mode"] = st.thrust.ignored_control_mode + st.torque.ignored_control_mode;
  sp["first_ignored_time_us"] =
      st.first_ignored_setpoint_us ? nlohmann::json(*st.first_ignored_setpoint_us) : nlohmann::json(nullptr);
  j["setpoints"] = sp;

  nlohmann::json by_command = nlohmann::json::object();
  for (const auto& [command, results] : st.command_results) {
    nlohmann::json r = nlohmann::json::object();
    for (const auto& [res, n] : results) r[result_name(res)] = n;
    by_command[std::to_string(command)] = r;
  }
  nlohmann::json log = nlohmann::json::array();
  for (const auto& rec : st.command_log) {
    log.push_back({{"time_us", rec.time_us},
                   {"command", rec.command},
                   {"param1", rec.param1},
                   {"param2", rec.param2},
                   {"result", rec.result},
                   {"result_name", result_name(rec.result)},
                   {"note", rec.note}});
  }
  j["commands"] = {{"received", st.commands},
                   {"other_target", st.commands_other_target},
                   {"by_command", by_command},
                   {"log", log}};

  nlohmann::json entries = nlohmann::json::array(), exits = nlohmann::json::array();
  for (const auto& e : st.offboard_entries) entries.push_back({{"time_us", e.time_us}, {"via", e.via}});
  for (const auto& e : st.offboard_exits) {
    exits.push_back({{"time_us", e.time_us},
                     {"heartbeat_age_s", e.heartbeat_age_s},
                     {"reason", e.reason},
                     {"to_nav_state", e.to_nav_state},
                     {"to_nav_state_name", nav_state_name(e.to_nav_state)}});
  }
  j["offboard"] = {{"entries", entries}, {"exits", exits}};
  nlohmann::json arming = nlohmann::json::array();
  for (const auto& a : st.arming_changes)
    arming.push_back({{"time_us", a.time_us}, {"armed", a.armed}, {"reason", a.reason}, {"why", a.why}});
  j["arming_changes"] = arming;
  return j;
}

}  // namespace pf::px4emu
