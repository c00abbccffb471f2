#include "controller/controller_core.hpp"

#include <cmath>

namespace pf::controller {
namespace {
constexpr double kMaxCoordinate = 1000.0;  // [m], as for mission files
constexpr double kMaxSpeed = 50.0;         // [m/s]
}  // namespace

ControllerCore::ControllerCore(const control::ControllerProfile& profile) : pbc_(profile.pbc) {}

bool ControllerCore::accept_setpoint(const control::Reference& r) {
  const bool valid = r.position.allFinite() && r.velocity.allFinite() && std::isfinite(r.yaw) &&
                     r.position.cwiseAbs().maxCoeff() <= kMaxCoordinate && r.velocity.cwiseAbs().maxCoeff() <= kMaxSpeed;
  if (!valid) {
    ++setpoints_rejected_;
    return false;
  }
  reference_ = r;
  have_reference_ = true;
  return true;
}

bool ControllerCore::on_pose(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, bool tracking_valid,
                             uint64_t stamp_ns) {
  if (!tracking_valid || !position.allFinite() || !velocity.allFinite()) {
    ++poses_rejected_;
    return false;
  }
  if (!have_reference_) return false;
  pbc_.update_position(position, velocity, reference_, static_cast<double>(stamp_ns) * 1e-9);
  have_position_output_ = true;
  mode_ = Mode::Flying;
  return true;
}

control::AttitudeLoopOutput ControllerCore::on_attitude(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body) {
  if (!have_position_output_ || !q.coeffs().allFinite() || !omega_body.allFinite()) return {};
  return pbc_.update_attitude(q, omega_body);
}

}  // namespace pf::controller
