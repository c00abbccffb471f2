#include "mocap_source/velocity_estimator.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pf::mocap_source {

VelocityEstimator::VelocityEstimator(double cutoff_hz, double max_gap_s)
    : cutoff_hz_(cutoff_hz), max_gap_s_(max_gap_s) {
  if (!(cutoff_hz > 0.0) || !(max_gap_s > 0.0)) {
    throw std::invalid_argument("velocity estimator: cutoff and gap must be positive");
  }
}

void VelocityEstimator::reset() {
  last_position_.reset();
  velocity_.setZero();
  have_velocity_ = false;
}

Eigen::Vector3d VelocityEstimator::update(const Eigen::Vector3d& position, uint64_t t_ns) {
  if (last_position_ && t_ns > last_t_ns_) {
    const double dt = static_cast<double>(t_ns - last_t_ns_) * 1e-9;
    if (dt > max_gap_s_) {
      velocity_.setZero();
      have_velocity_ = false;
    } else {
      const Eigen::Vector3d difference = (position - *last_position_) / dt;
      // The first difference is taken as it is: filtering it from zero would only add lag.
      const double a = have_velocity_ ? 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz_ * dt) : 1.0;
      velocity_ += a * (difference - velocity_);
      have_velocity_ = true;
    }
  }
  if (!last_position_ || t_ns > last_t_ns_) {
    last_position_ = position;
    last_t_ns_ = t_ns;
  }
  return velocity_;
}

}  // namespace pf::mocap_source
