#pragma once
// When the controller gives up on its inputs and how it then brings the vehicle down.
#include "config/yaml_config.hpp"
#include "control/pbc_config.hpp"

namespace pf::controller {

struct FailsafeConfig {
  double pose_timeout_s = 0;  // 0: 2.5 position-loop periods of the profile (1 / position_rate_hz)
  double imu_timeout_s = 0;   // 0: 2.5 attitude-loop periods
  // Flying with the last fresh pose older than this: `pose_late` in the status at once, while
  // FAILSAFE still waits for pose_timeout_s, so a loss is seen within a few frames without a
  // descent on every scheduling hiccup of a loaded host. 0: 2.5 position-loop periods.
  double pose_late_s = 0;
  double setpoint_timeout_s = 2.5;  // set-point publishers re-send at least every 1 s; 0: never stale
  // A pose bit-identical to the previous one is not fresh (only while Flying).
  bool detect_frozen_pose = true;
  double descent_speed_mps = 0.3;    // failsafe descent
  double descent_accel_mps2 = 1.0;   // max vertical acceleration asked for while reaching/holding it
  double vertical_gain_per_s = 3.0;  // vertical-speed loop gain on the dead-reckoned speed
  double ground_z_m = 0.0;
  // Keep descending until the dead-reckoned height is this far below ground_z, then thrust 0.
  double touchdown_margin_m = 0.3;
};

// 2.5 periods: one late sample is tolerated, two missing in a row are not.
inline constexpr double kTimeoutPeriods = 2.5;
inline constexpr double kLatePeriods = 2.5;

// Resolves the 0 defaults from the profile's rates (and setpoint_timeout_s = 0 to +infinity);
// throws std::invalid_argument for a negative or NaN timeout.
FailsafeConfig resolve(FailsafeConfig config, const control::ControllerProfile& profile);

// Reads the keys above from a `failsafe:` map over the defaults; refuses unknown keys and bad values
// with the file and key path. The result still has its 0 defaults: pass it through resolve().
FailsafeConfig read_failsafe_config(const config::Node& failsafe_map);

}  // namespace pf::controller
