#pragma once
// The paper's quality indicator, IAE = integral of |p_d - p| dt per axis, plus the magnitudes a
// lab engineer checks. Fed sample by sample, so the in-process simulation and the analysis of a
// distributed flight's log use the same arithmetic in the same order.
#include <Eigen/Geometry>

namespace pf::sim {

struct FlightSummary {
  Eigen::Vector3d iae_true = Eigen::Vector3d::Zero();  // against the true position [m s]
  Eigen::Vector3d iae_meas = Eigen::Vector3d::Zero();  // against the measured position [m s]
  double final_position_error_m = 0.0;
  double max_tilt_deg = 0.0;
  double max_thrust_n = 0.0;
  double max_torque_nm = 0.0;  // largest body-torque norm commanded
};

class FlightMetrics {
 public:
  // One plant sample (held for dt) of the true state against the set-point in force.
  void add_truth(double dt, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                 const Eigen::Vector3d& reference);
  // One position-loop sample (held for dt) of the measured position.
  void add_measured(double dt, const Eigen::Vector3d& measured_position, const Eigen::Vector3d& reference);
  void add_command(double thrust, const Eigen::Vector3d& torque_body);
  void finish(const Eigen::Vector3d& final_position, const Eigen::Vector3d& final_reference);
  const FlightSummary& summary() const { return summary_; }

 private:
  FlightSummary summary_;
};

}  // namespace pf::sim
