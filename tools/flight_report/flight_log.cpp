#include "tools/flight_report/flight_log.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "tools/flight_report/csv_table.hpp"

namespace pf::report {
namespace {

struct Columns {
  const CsvTable& t;
  Eigen::Vector3d vec3(std::size_t row, const std::string& name) const {
    return {t.number(row, t.column(name + "_x")), t.number(row, t.column(name + "_y")), t.number(row, t.column(name + "_z"))};
  }
  Eigen::Quaterniond quat(std::size_t row, const std::string& name) const {
    return Eigen::Quaterniond(t.number(row, t.column(name + "_w")), t.number(row, t.column(name + "_x")),
                              t.number(row, t.column(name + "_y")), t.number(row, t.column(name + "_z")));
  }
  uint64_t u64(std::size_t row, const std::string& name) const { return t.integer(row, t.column(name)); }
  double num(std::size_t row, const std::string& name) const { return t.number(row, t.column(name)); }
  bool mine(std::size_t row, uint32_t vehicle) const { return u64(row, "vehicle_id") == vehicle; }
};

std::string file_in(const std::string& dir, const char* name) {
  const auto p = std::filesystem::path(dir) / name;
  if (!std::filesystem::exists(p)) throw std::runtime_error(p.string() + ": missing (was pf-logger recording this topic?)");
  return p.string();
}

}  // namespace

FlightLog load_csv_log(const std::string& dir, uint32_t vehicle) {
  FlightLog log;
  {
    const auto t = CsvTable::load(file_in(dir, "pf_sim_truth.csv"));
    const Columns c{t};
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (!c.mine(r, vehicle)) continue;
      TruthSample s;
      s.stamp_ns = c.u64(r, "stamp_ns");
      s.step = c.u64(r, "step");
      s.state.position = c.vec3(r, "position");
      s.state.velocity = c.vec3(r, "velocity");
      s.state.orientation = c.quat(r, "orientation");
      s.state.omega_body = c.vec3(r, "omega_body");
      log.truth.push_back(s);
    }
  }
  {
    const auto t = CsvTable::load(file_in(dir, "pf_mocap_pose.csv"));
    const Columns c{t};
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (!c.mine(r, vehicle)) continue;
      log.poses.push_back({c.u64(r, "stamp_ns"), c.u64(r, "tracking_valid") != 0, c.vec3(r, "position")});
    }
  }
  {
    const auto t = CsvTable::load(file_in(dir, "pf_setpoint.csv"));
    const Columns c{t};
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (!c.mine(r, vehicle)) continue;
      SetpointSample s;
      s.stamp_ns = c.u64(r, "stamp_ns");
      s.reference.position = c.vec3(r, "position");
      s.reference.velocity = c.vec3(r, "velocity");
      s.reference.yaw = c.num(r, "yaw");
      log.setpoints.push_back(s);
    }
  }
  {
    const auto t = CsvTable::load(file_in(dir, "pf_vehicle_command.csv"));
    const Columns c{t};
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (!c.mine(r, vehicle)) continue;
      log.commands.push_back({c.u64(r, "state_stamp_ns"), c.num(r, "thrust"), c.vec3(r, "torque_body")});
    }
  }
  {
    const auto t = CsvTable::load(file_in(dir, "pf_controller_status.csv"));
    const Columns c{t};
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (!c.mine(r, vehicle)) continue;
      StatusSample s;
      s.stamp_ns = c.u64(r, "stamp_ns");
      s.position.force_world = c.vec3(r, "force_world");
      s.position.q_desired = c.quat(r, "q_desired");
      s.position.omega_desired = c.vec3(r, "omega_desired");
      s.position.thrust = c.num(r, "thrust");
      log.statuses.push_back(s);
    }
  }
  return log;
}

FlightAnalysis analyse(const FlightLog& in, const std::function<void(const sim::StepRecord&)>& on_step) {
  FlightLog log = in;
  auto by_stamp = [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; };
  std::stable_sort(log.truth.begin(), log.truth.end(), [](const auto& a, const auto& b) { return a.step < b.step; });
  std::stable_sort(log.poses.begin(), log.poses.end(), by_stamp);
  std::stable_sort(log.setpoints.begin(), log.setpoints.end(), by_stamp);
  std::stable_sort(log.statuses.begin(), log.statuses.end(), by_stamp);
  std::stable_sort(log.commands.begin(), log.commands.end(),
                   [](const auto& a, const auto& b) { return a.state_stamp_ns < b.state_stamp_ns; });
  if (log.truth.size() < 2) throw std::runtime_error("the log holds fewer than 2 truth samples");
  if (log.setpoints.empty()) throw std::runtime_error("the log holds no set-point");
  for (std::size_t i = 0; i < log.truth.size(); ++i) {
    if (log.truth[i].step != i) throw std::runtime_error("truth step " + std::to_string(i) + " is missing from the log");
  }
  FlightAnalysis a;
  a.steps = log.truth.size() - 1;
  if (log.commands.size() < a.steps) {
    throw std::runtime_error("the log holds " + std::to_string(log.commands.size()) + " commands for " + std::to_string(a.steps) + " steps");
  }
  a.timing.attitude_period_ns = log.truth[1].stamp_ns - log.truth[0].stamp_ns;
  a.timing.position_divider = 1;
  if (log.poses.size() >= 2) {
    a.timing.position_divider = static_cast<uint32_t>((log.poses[1].stamp_ns - log.poses[0].stamp_ns) / a.timing.attitude_period_ns);
  }

  sim::FlightMetrics metrics;
  const double dt_att = a.timing.attitude_period_s();
  std::size_t sp = 0, pose = 0, status = 0;
  sim::StepRecord rec;
  for (uint64_t k = 0; k < a.steps; ++k) {
    const uint64_t stamp = log.truth[k].stamp_ns;
    while (sp + 1 < log.setpoints.size() && log.setpoints[sp + 1].stamp_ns <= stamp) ++sp;
    rec.step = k;
    rec.t = a.timing.time_s(k);
    rec.truth = log.truth[k].state;
    rec.reference = log.setpoints[sp].reference;
    rec.position_updated = false;
    while (pose < log.poses.size() && log.poses[pose].stamp_ns <= stamp) {
      if (log.poses[pose].stamp_ns == stamp && log.poses[pose].tracking_valid) {
        rec.position_updated = true;
        rec.pose.position = log.poses[pose].position;
        metrics.add_measured(a.timing.position_period_s(), rec.pose.position, rec.reference.position);
      }
      ++pose;
    }
    while (status < log.statuses.size() && log.statuses[status].stamp_ns <= stamp) rec.position = log.statuses[status++].position;
    const CommandSample& cmd = log.commands[k];
    if (cmd.state_stamp_ns != stamp) throw std::runtime_error("no command answers step " + std::to_string(k));
    rec.command.thrust = cmd.thrust;
    rec.command.torque_body = cmd.torque_body;
    metrics.add_truth(dt_att, rec.truth.position, rec.truth.orientation, rec.reference.position);
    metrics.add_command(cmd.thrust, cmd.torque_body);
    if (on_step) on_step(rec);
  }
  const uint64_t final_stamp = log.truth[a.steps].stamp_ns;
  while (sp + 1 < log.setpoints.size() && log.setpoints[sp + 1].stamp_ns <= final_stamp) ++sp;
  metrics.finish(log.truth[a.steps].state.position, log.setpoints[sp].reference.position);
  a.summary = metrics.summary();
  return a;
}

}  // namespace pf::report
