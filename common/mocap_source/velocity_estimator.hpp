#pragma once
// Velocity for systems that give none (NatNet, VRPN): the finite difference of consecutive
// positions over their capture times, smoothed by a first-order low-pass filter
//   v_k = v_{k-1} + a (d_k - v_{k-1}),  a = 1 - exp(-2 pi f_c dt),  d_k = (p_k - p_{k-1}) / dt
// with cutoff f_c. It lags the true velocity by half a frame (the difference) plus dt (1 - a) / a
// (the filter): 5 + 4 ms at 100 Hz frames and the default 20 Hz. The first sample after a reset, or a gap
// longer than `max_gap_s`, restarts the estimate at zero: a stale difference is worse than none.
#include <Eigen/Core>
#include <cstdint>
#include <optional>

namespace pf::mocap_source {

class VelocityEstimator {
 public:
  explicit VelocityEstimator(double cutoff_hz = 20.0, double max_gap_s = 0.25);
  // A new position at capture time t_ns; returns the estimate (zero until two samples are known).
  Eigen::Vector3d update(const Eigen::Vector3d& position, uint64_t t_ns);
  void reset();

 private:
  double cutoff_hz_, max_gap_s_;
  std::optional<Eigen::Vector3d> last_position_;
  uint64_t last_t_ns_ = 0;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  bool have_velocity_ = false;
};

}  // namespace pf::mocap_source
