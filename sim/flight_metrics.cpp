#include "sim/flight_metrics.hpp"

#include <algorithm>
#include <numbers>

#include "math/quaternion.hpp"

namespace pf::sim {

void FlightMetrics::add_truth(double dt, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                              const Eigen::Vector3d& reference) {
  summary_.iae_true += (reference - position).cwiseAbs() * dt;
  summary_.max_tilt_deg = std::max(summary_.max_tilt_deg, math::tilt_angle(orientation) * 180.0 / std::numbers::pi);
}

void FlightMetrics::add_measured(double dt, const Eigen::Vector3d& measured_position,
                                 const Eigen::Vector3d& reference) {
  summary_.iae_meas += (reference - measured_position).cwiseAbs() * dt;
}

void FlightMetrics::add_command(double thrust, const Eigen::Vector3d& torque_body) {
  summary_.max_thrust_n = std::max(summary_.max_thrust_n, thrust);
  summary_.max_torque_nm = std::max(summary_.max_torque_nm, torque_body.norm());
}

void FlightMetrics::finish(const Eigen::Vector3d& final_position, const Eigen::Vector3d& final_reference) {
  summary_.final_position_error_m = (final_position - final_reference).norm();
}

}  // namespace pf::sim
