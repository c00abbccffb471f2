#include "tools/reproduce/reproduce_report.hpp"

#include <cmath>
#include <fmt/format.h>

namespace pf::reproduce {
namespace {

// PBC row of the paper's Table 2 (IAE x, y, z).
constexpr double kPaperIae[3] = {13.08, 13.08, 11.98};

Eigen::Vector3d sample_std(const std::vector<Eigen::Vector3d>& v, const Eigen::Vector3d& mean) {
  if (v.size() < 2) return Eigen::Vector3d::Zero();
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  for (const auto& x : v) acc += (x - mean).cwiseAbs2();
  return (acc / static_cast<double>(v.size() - 1)).cwiseSqrt();
}

nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

SeedStatistics aggregate(const std::vector<sim::ClosedLoopResult>& runs, const std::vector<uint64_t>& seeds) {
  SeedStatistics s;
  s.seeds = runs.size();
  std::vector<Eigen::Vector3d> iae_true, iae_meas;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    if (r.diverged && !s.diverged) {
      s.diverged = true;
      s.divergence = fmt::format("seed {} at t = {:.4f} s: {}", seeds[i], r.divergence_time_s, r.divergence_reason);
    }
    iae_true.push_back(r.summary.iae_true);
    iae_meas.push_back(r.summary.iae_meas);
    s.final_position_error_m += r.summary.final_position_error_m / static_cast<double>(runs.size());
    s.max_tilt_deg += r.summary.max_tilt_deg / static_cast<double>(runs.size());
    s.max_thrust_n += r.summary.max_thrust_n / static_cast<double>(runs.size());
    s.max_torque_nm += r.summary.max_torque_nm / static_cast<double>(runs.size());
  }
  for (const auto& v : iae_true) s.iae_true_mean += v / static_cast<double>(runs.size());
  for (const auto& v : iae_meas) s.iae_meas_mean += v / static_cast<double>(runs.size());
  s.iae_true_std = sample_std(iae_true, s.iae_true_mean);
  s.iae_meas_std = sample_std(iae_meas, s.iae_meas_mean);
  return s;
}

nlohmann::json to_json(const RunDescription& run, const SeedStatistics& s) {
  nlohmann::json j;
  j["profile"] = run.profile;
  j["attitude_rate_hz"] = run.attitude_rate_hz;
  j["position_rate_hz"] = run.position_rate_hz;
  j["noise"] = run.noise;
  j["seeds"] = s.seeds;
  j["diverged"] = s.diverged;
  if (s.diverged) {
    j["divergence"] = s.divergence;
    return j;  // numbers of a divergent run mean nothing
  }
  j["iae_true"] = vec(s.iae_true_mean);
  j["iae_meas"] = vec(s.iae_meas_mean);
  j["iae_true_std"] = vec(s.iae_true_std);
  j["iae_meas_std"] = vec(s.iae_meas_std);
  j["final_position_error_m"] = s.final_position_error_m;
  j["max_tilt_deg"] = s.max_tilt_deg;
  j["max_thrust_n"] = s.max_thrust_n;
  j["max_torque_nm"] = s.max_torque_nm;
  return j;
}

std::string format_table(const RunDescription& run, const SeedStatistics& s) {
  std::string out = fmt::format("Section 5 scenario: profile {}, attitude {} Hz, position {} Hz, noise {}, {} s, {} seed(s)\n",
                                run.profile, run.attitude_rate_hz, run.position_rate_hz, run.noise, run.duration_s, s.seeds);
  const bool spread = s.seeds > 1;
  auto row = [&](const char* label, const Eigen::Vector3d& mean, const Eigen::Vector3d& sd) {
    if (spread) {
      return fmt::format("  {:<26}{:>8.3f} ±{:<6.3f}{:>8.3f} ±{:<6.3f}{:>8.3f} ±{:<6.3f}\n", label, mean.x(), sd.x(),
                         mean.y(), sd.y(), mean.z(), sd.z());
    }
    return fmt::format("  {:<26}{:>10.4f}{:>10.4f}{:>10.4f}\n", label, mean.x(), mean.y(), mean.z());
  };
  out += spread ? fmt::format("  {:<26}{:>15}{:>15}{:>15}\n", "IAE [m s] (mean ± std)", "x", "y", "z")
                : fmt::format("  {:<26}{:>10}{:>10}{:>10}\n", "IAE [m s]", "x", "y", "z");
  out += row("against true position", s.iae_true_mean, s.iae_true_std);
  out += row("against measured position", s.iae_meas_mean, s.iae_meas_std);
  out += spread ? fmt::format("  {:<26}{:>8.2f}{:>15.2f}{:>15.2f}\n", "paper Table 2 (PBC)", kPaperIae[0], kPaperIae[1], kPaperIae[2])
                : fmt::format("  {:<26}{:>10.2f}{:>10.2f}{:>10.2f}\n", "paper Table 2 (PBC)", kPaperIae[0], kPaperIae[1], kPaperIae[2]);
  out += fmt::format("  final position error {:.4g} m, max tilt {:.1f} deg, max thrust {:.3f} N, max torque {:.3g} N m\n",
                     s.final_position_error_m, s.max_tilt_deg, s.max_thrust_n, s.max_torque_nm);
  return out;
}

}  // namespace pf::reproduce
