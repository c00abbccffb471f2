#pragma once
// Aggregation over seeds and the two outputs of pf-reproduce: a table for people, JSON for scripts.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"

namespace pf::reproduce {

struct RunDescription {
  std::string profile;
  double attitude_rate_hz = 0.0;
  double position_rate_hz = 0.0;
  std::string noise;
  double duration_s = 0.0;
};

struct SeedStatistics {
  Eigen::Vector3d iae_true_mean = Eigen::Vector3d::Zero(), iae_true_std = Eigen::Vector3d::Zero();
  Eigen::Vector3d iae_meas_mean = Eigen::Vector3d::Zero(), iae_meas_std = Eigen::Vector3d::Zero();
  double final_position_error_m = 0.0, max_tilt_deg = 0.0, max_thrust_n = 0.0, max_torque_nm = 0.0;
  std::size_t seeds = 0;
  bool diverged = false;
  std::string divergence;  // first divergence: "seed S at t = T s: reason"
};

SeedStatistics aggregate(const std::vector<sim::ClosedLoopResult>& runs, const std::vector<uint64_t>& seeds);

// The JSON object shared with `tools/fly --json`.
nlohmann::json to_json(const RunDescription& run, const SeedStatistics& stats);
std::string format_table(const RunDescription& run, const SeedStatistics& stats);

}  // namespace pf::reproduce
