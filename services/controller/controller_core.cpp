#include "controller/controller_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "math/quaternion.hpp"

namespace pf::controller {
namespace {
constexpr double kMaxCoordinate = 1000.0;  // [m], as for mission files
constexpr double kMaxSpeed = 50.0;         // [m/s]
constexpr double kMinCosTilt = 0.5;        // tilt compensation stops at 60 deg: beyond, it only overshoots

// A clock that steps back (or equal stamps) means "just now", never a huge unsigned age.
double age_s(uint64_t now_ns, uint64_t since_ns) {
  return now_ns > since_ns ? static_cast<double>(now_ns - since_ns) * 1e-9 : 0.0;
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", s);
  return text;
}

std::string age_text(double age, double limit) { return seconds(age) + " old, limit " + seconds(limit); }

// Ages are compared in whole nanoseconds so that a sample exactly one timeout old is still fresh
// on every machine, whatever 1e-9 rounds to.
uint64_t to_ns(double s) {
  return std::isfinite(s) ? static_cast<uint64_t>(std::llround(s * 1e9))
                          : std::numeric_limits<uint64_t>::max();
}

bool older_than(uint64_t now_ns, uint64_t since_ns, uint64_t limit_ns) {
  return now_ns > since_ns && now_ns - since_ns > limit_ns;
}

bool within(const std::optional<uint64_t>& since_ns, uint64_t now_ns, uint64_t limit_ns) {
  return since_ns && !older_than(now_ns, *since_ns, limit_ns);
}

// Heading of body x in the world xy plane: what the vehicle keeps while it descends level.
double heading(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}
}  // namespace

ControllerCore::ControllerCore(const control::ControllerProfile& profile, const FailsafeConfig& failsafe)
    : pbc_(profile.pbc),
      failsafe_(resolve(failsafe, profile)),
      pose_limit_ns_(to_ns(failsafe_.pose_timeout_s)),
      imu_limit_ns_(to_ns(failsafe_.imu_timeout_s)),
      setpoint_limit_ns_(to_ns(failsafe_.setpoint_timeout_s)),
      pose_late_ns_(to_ns(failsafe_.pose_late_s)) {}

bool ControllerCore::admit_setpoint(const control::Reference& r) {
  const bool valid = r.position.allFinite() && r.velocity.allFinite() && std::isfinite(r.yaw) &&
                     r.position.cwiseAbs().maxCoeff() <= kMaxCoordinate &&
                     r.velocity.cwiseAbs().maxCoeff() <= kMaxSpeed;
  if (!valid) ++setpoints_rejected_;
  return valid;
}

bool ControllerCore::accept_setpoint(const control::Reference& r, uint64_t now_ns) {
  if (!admit_setpoint(r)) return false;
  reference_ = r;
  setpoint_fresh_ns_ = now_ns;
  if (setpoint_stale_) {
    setpoint_stale_ = false;
    if (mode_ == Mode::Flying) reason_.clear();
  }
  return true;
}

bool ControllerCore::on_pose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                             const Eigen::Vector3d& velocity, bool tracking_valid, uint64_t stamp_ns,
                             uint64_t now_ns) {
  if (!tracking_valid || !position.allFinite() || !orientation.coeffs().allFinite() ||
      !velocity.allFinite()) {
    ++poses_rejected_;
    ++poses_rejected_since_fresh_;
    return false;
  }
  // Real motion capture is never bit-exact twice while the vehicle flies: a repeat is a bridge
  // re-sending its last frame. Not while Idle or Failsafe, nor while armed but resting on the ground
  // with about its weight in thrust or less (waiting for a take-off): an ideal simulated vehicle at
  // rest repeats. Once the thrust clearly lifts it, a pose that does not move is frozen again.
  // Nor while the IMU (attitude, rate and specific force) has not changed either since the last
  // fresh pose: an ideal simulated hover settles on a floating-point fixed point (seen after ~20 s
  // of a noise-free realtime hover) where the pose repeats and the IMU changes in its last bits
  // only (the velocity creeps by 1e-16 m/s a step). A stuck bridge repeats while the IMU goes on
  // changing by far more than its noise; an IMU without specific force cannot tell.
  const auto& pbc = pbc_.config();
  const bool resting = last_output_.thrust <= kRestingThrustRatio * pbc.mass_kg * pbc.gravity &&
                       position.z() <= failsafe_.ground_z_m + kRestingHeightM;
  if (mode_ == Mode::Flying && failsafe_.detect_frozen_pose && !resting && imu_moved_since_pose_ &&
      last_pose_ && position == last_pose_->position &&
      orientation.coeffs() == last_pose_->orientation.coeffs()) {
    ++poses_frozen_;
    ++poses_frozen_since_fresh_;
    return false;
  }
  last_pose_ = Pose{position, orientation, velocity, stamp_ns};
  pose_fresh_ns_ = now_ns;
  pose_fed_ = false;
  imu_moved_since_pose_ = false;
  still_q_ = last_q_;
  still_omega_ = last_omega_;
  still_accel_ = last_accel_;
  poses_rejected_since_fresh_ = poses_frozen_since_fresh_ = 0;
  // In Failsafe the pose that could not be trusted a moment ago does not steer the descent.
  if (mode_ == Mode::Failsafe) return false;
  z_est_ = position.z();
  vz_est_ = velocity.z();
  reckoned_ns_ = now_ns;
  if (!setpoint_fresh_ns_) return false;
  run_position_loop(*last_pose_);
  if (auto_arm_due(now_ns)) enter_flying(now_ns);
  return true;
}

std::optional<control::AttitudeLoopOutput> ControllerCore::on_attitude(
    const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body, uint64_t now_ns,
    const std::optional<Eigen::Vector3d>& accel_body) {
  if (!q.coeffs().allFinite() || !omega_body.allFinite()) {
    ++imu_rejected_;
    check(now_ns);
    return std::nullopt;
  }
  imu_fresh_ns_ = now_ns;
  const bool has_accel = accel_body && accel_body->allFinite();
  // Against the sample the last fresh pose came with, so a slow drift adds up.
  if (!has_accel || q.angularDistance(still_q_) > kStillTolerance ||
      (omega_body - still_omega_).norm() > kStillTolerance ||
      (*accel_body - still_accel_).norm() > kStillTolerance)
    imu_moved_since_pose_ = true;
  last_q_ = q;
  last_omega_ = omega_body;
  if (has_accel) last_accel_ = *accel_body;
  // A measured specific force describes the interval that just ended, as the last command was
  // meant to; measured, it also holds when the vehicle's mass or motors differ from the model.
  const control::PbcConfig& model = pbc_.config();
  if (accel_body && accel_body->allFinite())
    interval_accel_z_ = (q * *accel_body).z() - model.gravity;
  else
    interval_accel_z_ = commanded_accel_z_;
  dead_reckon(now_ns);
  check(now_ns);
  if (auto_arm_due(now_ns)) enter_flying(now_ns);

  control::AttitudeLoopOutput out;
  if (mode_ != Mode::Failsafe) {
    if (have_position_output_) out = pbc_.update_attitude(q, omega_body);
  } else if (cause_ == Cause::PoseLost && !landed_) {
    out = descent(q, omega_body);
  }
  last_output_ = out;
  const control::PbcConfig& c = pbc_.config();
  commanded_accel_z_ = (q * Eigen::Vector3d(0.0, 0.0, out.thrust)).z() / c.mass_kg - c.gravity;
  return out;
}

bool ControllerCore::check(uint64_t now_ns) {
  const Mode mode_before = mode_;
  const std::string reason_before = reason_;
  const bool late_before = pose_late_;
  const FailsafeConfig& f = failsafe_;
  setpoint_stale_ = setpoint_fresh_ns_ && older_than(now_ns, *setpoint_fresh_ns_, setpoint_limit_ns_);

  // Without attitude there is neither a law nor a descent, so this also ends a descent.
  const bool descending = mode_ == Mode::Failsafe && cause_ == Cause::PoseLost && !landed_;
  if (mode_ == Mode::Flying || descending) {
    const uint64_t imu_since = imu_fresh_ns_ ? *imu_fresh_ns_ : flying_since_ns_;
    if (older_than(now_ns, imu_since, imu_limit_ns_)) {
      enter_failsafe(Cause::ImuLost,
                     "IMU lost: " + std::string(imu_fresh_ns_ ? "last sample " : "no sample since arming, ") +
                         seconds(age_s(now_ns, imu_since)) + " old (limit " + seconds(f.imu_timeout_s) + ")");
    }
  }
  if (mode_ == Mode::Flying) {
    const uint64_t pose_since = pose_fresh_ns_.value_or(0);
    if (older_than(now_ns, pose_since, pose_limit_ns_)) {
      std::string reason = "pose lost: last fresh pose " + seconds(age_s(now_ns, pose_since)) +
                           " old (limit " + seconds(f.pose_timeout_s) + ")";
      if (poses_frozen_since_fresh_ > 0)
        reason += ", " + std::to_string(poses_frozen_since_fresh_) + " frozen since";
      if (poses_rejected_since_fresh_ > 0) {
        reason += ", " + std::to_string(poses_rejected_since_fresh_) + " invalid since";
      }
      char speed[32];
      std::snprintf(speed, sizeof speed, "%.2f m/s", f.descent_speed_mps);
      enter_failsafe(Cause::PoseLost, reason + "; descending at " + speed);
    } else {
      reason_ = setpoint_stale_ ? "set-point stale, holding the last one" : "";
    }
  }
  if (mode_ == Mode::Failsafe && cause_ == Cause::PoseLost && !landed_ &&
      (z_est_ <= f.ground_z_m - f.touchdown_margin_m ||
       (still_since_ns_ && now_ns - *still_since_ns_ >= kStillForLandingNs))) {
    landed_ = true;
    reason_ = "failsafe descent: touched down, motors off";
  }
  // After the failsafe decision: once FAILSAFE, the mode says more than lateness.
  pose_late_ = mode_ == Mode::Flying && older_than(now_ns, pose_fresh_ns_.value_or(0), pose_late_ns_);
  return mode_ != mode_before || reason_ != reason_before || pose_late_ != late_before;
}

bool ControllerCore::inputs_fresh(uint64_t now_ns) const {
  return within(pose_fresh_ns_, now_ns, pose_limit_ns_) && within(imu_fresh_ns_, now_ns, imu_limit_ns_) &&
         within(setpoint_fresh_ns_, now_ns, setpoint_limit_ns_);
}

bool ControllerCore::arm(uint64_t now_ns, std::string* why) {
  if (mode_ == Mode::Flying) return true;
  if (!inputs_fresh(now_ns)) {
    if (why) *why = stale_inputs(now_ns);
    return false;
  }
  if (mode_ == Mode::Failsafe) {
    // The position loop last ran before the failsafe: start it afresh on the current pose.
    pbc_.reset();
    have_position_output_ = false;
    pose_fed_ = false;
    z_est_ = last_pose_->position.z();
    vz_est_ = last_pose_->velocity.z();
    reckoned_ns_ = *pose_fresh_ns_;
  }
  // A pose that came before the set-point has not run the loop: without this the first
  // commands after arming would be zero thrust.
  if (!pose_fed_) run_position_loop(*last_pose_);
  enter_flying(now_ns);
  return true;
}

void ControllerCore::disarm() {
  if (mode_ == Mode::Failsafe) {
    pbc_.reset();
    have_position_output_ = false;
    pose_fed_ = false;
  }
  mode_ = Mode::Idle;
  cause_ = Cause::None;
  landed_ = false;
  arm_when_ready_ = false;  // a KILL before the first pose must not be undone by it
  reason_ = "not armed";
}

bool ControllerCore::auto_arm_due(uint64_t now_ns) const {
  return arm_when_ready_ && mode_ == Mode::Idle && pose_fed_ &&
         within(pose_fresh_ns_, now_ns, pose_limit_ns_) && setpoint_fresh_ns_ &&
         (!imu_fresh_ns_ || within(imu_fresh_ns_, now_ns, imu_limit_ns_));
}

void ControllerCore::enter_flying(uint64_t now_ns) {
  mode_ = Mode::Flying;
  cause_ = Cause::None;
  landed_ = false;
  arm_when_ready_ = false;
  flying_since_ns_ = now_ns;
  setpoint_stale_ = setpoint_fresh_ns_ && older_than(now_ns, *setpoint_fresh_ns_, setpoint_limit_ns_);
  reason_ = setpoint_stale_ ? "set-point stale, holding the last one" : "";
}

void ControllerCore::enter_failsafe(Cause cause, const std::string& reason) {
  if (cause == Cause::PoseLost) level_ = math::yaw_rotation(heading(last_q_));
  mode_ = Mode::Failsafe;
  cause_ = cause;
  landed_ = false;
  descent_established_ = false;
  still_since_ns_.reset();
  descent_integral_ = 0.0;
  failsafe_since_ns_.reset();
  reason_ = reason;
}

void ControllerCore::run_position_loop(const Pose& pose) {
  pbc_.update_position(pose.position, pose.velocity, reference_, static_cast<double>(pose.stamp_ns) * 1e-9);
  have_position_output_ = true;
  pose_fed_ = true;
}

void ControllerCore::dead_reckon(uint64_t now_ns) {
  if (!last_pose_ || landed_) return;
  // The last command acts from when it was sent until now: constant acceleration over the step.
  const double dt = age_s(now_ns, reckoned_ns_);
  z_est_ += vz_est_ * dt + 0.5 * interval_accel_z_ * dt * dt;
  vz_est_ += interval_accel_z_ * dt;
  reckoned_ns_ = now_ns;
  // Land detection that does not need the height: a descent that was under way and has stopped
  // (the ground pushes back, which a measured specific force shows) for kStillForLanding.
  if (mode_ == Mode::Failsafe && cause_ == Cause::PoseLost) {
    const double speed = failsafe_.descent_speed_mps;
    if (vz_est_ < -0.5 * speed) descent_established_ = true;
    // Integrated once the proportional loop has had a second to reach the set speed, so the
    // approach does not wind it up; clamped so that the integral alone never asks for more than
    // the allowed acceleration.
    if (!failsafe_since_ns_) failsafe_since_ns_ = now_ns;
    if (now_ns - *failsafe_since_ns_ >= kIntegrateAfterNs) {
      const double limit = failsafe_.descent_accel_mps2 / kDescentIntegralGain;
      descent_integral_ = std::clamp(descent_integral_ + (-speed - vz_est_) * dt, -limit, limit);
    }
    if (descent_established_ && vz_est_ > -0.2 * speed) {
      if (!still_since_ns_) still_since_ns_ = now_ns;
    } else {
      still_since_ns_.reset();
    }
  }
}

control::AttitudeLoopOutput ControllerCore::descent(const Eigen::Quaterniond& q,
                                                    const Eigen::Vector3d& omega_body) const {
  const FailsafeConfig& f = failsafe_;
  const control::PbcConfig& c = pbc_.config();
  // PI on the vertical speed: the integral takes up what the model's hover thrust gets wrong
  // (mass, motors), which a measured specific force reveals.
  const double accel = std::clamp(
      f.vertical_gain_per_s * (-f.descent_speed_mps - vz_est_) + kDescentIntegralGain * descent_integral_,
      -f.descent_accel_mps2, f.descent_accel_mps2);
  const double cos_tilt = (q * Eigen::Vector3d::UnitZ()).z();
  const double thrust = std::max(0.0, c.mass_kg * (c.gravity + accel) / std::max(cos_tilt, kMinCosTilt));
  return pbc_.attitude_towards(level_, thrust, q, omega_body);
}

std::string ControllerCore::stale_inputs(uint64_t now_ns) const {
  const FailsafeConfig& f = failsafe_;
  std::string text;
  auto add = [&](const char* name, const std::optional<uint64_t>& since, uint64_t limit_ns, double timeout_s,
                 const char* missing) {
    std::string part;
    if (!since) {
      part = missing;
    } else if (older_than(now_ns, *since, limit_ns)) {
      part = std::string(name) + " stale (" + age_text(age_s(now_ns, *since), timeout_s) + ")";
    }
    if (!part.empty()) text += (text.empty() ? "" : "; ") + part;
  };
  add("pose", pose_fresh_ns_, pose_limit_ns_, f.pose_timeout_s, "no valid pose yet");
  add("IMU", imu_fresh_ns_, imu_limit_ns_, f.imu_timeout_s, "no IMU sample yet");
  add("set-point", setpoint_fresh_ns_, setpoint_limit_ns_, f.setpoint_timeout_s, "no set-point yet");
  return text;
}

}  // namespace pf::controller
