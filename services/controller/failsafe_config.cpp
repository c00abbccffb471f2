#include "controller/failsafe_config.hpp"

#include <limits>
#include <stdexcept>

namespace pf::controller {

FailsafeConfig resolve(FailsafeConfig c, const control::ControllerProfile& profile) {
  // Negative or NaN would turn into "never stale" further on: a silent loss of the failsafe.
  for (const double t : {c.pose_timeout_s, c.pose_late_s, c.imu_timeout_s, c.setpoint_timeout_s}) {
    if (!(t >= 0.0)) throw std::invalid_argument("failsafe timeouts must be >= 0 s (0: default)");
  }
  if (c.pose_timeout_s == 0.0) c.pose_timeout_s = kTimeoutPeriods / profile.position_rate_hz;
  if (c.pose_late_s == 0.0) c.pose_late_s = kLatePeriods / profile.position_rate_hz;
  if (c.imu_timeout_s == 0.0) c.imu_timeout_s = kTimeoutPeriods / profile.attitude_rate_hz;
  if (c.setpoint_timeout_s == 0.0) c.setpoint_timeout_s = std::numeric_limits<double>::infinity();
  return c;
}

FailsafeConfig read_failsafe_config(const config::Node& node) {
  using config::Range;
  node.require_keys_within({"pose_timeout_s", "pose_late_s", "imu_timeout_s", "setpoint_timeout_s",
                            "detect_frozen_pose", "descent_speed_mps", "descent_accel_mps2",
                            "vertical_gain_per_s", "ground_z_m", "touchdown_margin_m"});
  const double inf = std::numeric_limits<double>::infinity();
  const Range timeout{0.0, 3600.0};  // 0 = the default, resolved later
  const Range positive{0.0, inf, true};
  FailsafeConfig c;
  node.read("pose_timeout_s", c.pose_timeout_s, timeout);
  node.read("pose_late_s", c.pose_late_s, timeout);
  node.read("imu_timeout_s", c.imu_timeout_s, timeout);
  node.read("setpoint_timeout_s", c.setpoint_timeout_s, timeout);
  node.read("detect_frozen_pose", c.detect_frozen_pose);
  node.read("descent_speed_mps", c.descent_speed_mps, positive);
  node.read("descent_accel_mps2", c.descent_accel_mps2, positive);
  node.read("vertical_gain_per_s", c.vertical_gain_per_s, positive);
  node.read("ground_z_m", c.ground_z_m);
  node.read("touchdown_margin_m", c.touchdown_margin_m, {0.0, inf});
  return c;
}

}  // namespace pf::controller
