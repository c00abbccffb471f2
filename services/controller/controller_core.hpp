#pragma once
// What the controller decides besides the law itself: which inputs are valid and fresh, when it
// flies, and how it comes down when it loses them. No DDS and no clock here: the service feeds it
// samples in the order they are to be processed, each with `now_ns` of the controller's clock
// (simulated time in lockstep, a monotonic host clock in realtime), so tests are deterministic.
#include <cstdint>
#include <optional>
#include <string>

#include "control/pbc_controller.hpp"
#include "controller/failsafe_config.hpp"

namespace pf::controller {

enum class Mode : uint8_t { Idle = 0, Flying = 1, Failsafe = 2 };  // values of the IDL MODE_*

// Idle: not armed; the law still runs so the command stream stays fresh (the vehicle ignores it
// while disarmed). Flying: the PBC law. Failsafe: pose lost -> level descent on a dead-reckoned
// height, then motors off; IMU lost -> zero thrust and torque. Only arm() leaves Failsafe.
class ControllerCore {
 public:
  // `failsafe` is resolved against the profile's rates here.
  explicit ControllerCore(const control::ControllerProfile& profile, const FailsafeConfig& failsafe = {});

  // Idle or Failsafe -> Flying if inputs_fresh(now_ns); otherwise false, and `why` (if given)
  // names each stale input with its age. Flying stays Flying (true).
  bool arm(uint64_t now_ns, std::string* why = nullptr);
  // DISARM and KILL: -> Idle. Also cancels a pending set_arm_when_ready.
  void disarm();
  // Lockstep starts armed: arm once, the first time a valid pose runs the position loop with a
  // set-point known (as the controller always did). Two differences from arm(): the step's IMU
  // sample is processed after its poses, so an IMU not yet heard from does not hold it back (it
  // must then arrive within imu_timeout of arming), and a set-point need only be known, not
  // fresh, because lockstep set-point sources publish only on change. One-shot.
  void set_arm_when_ready(bool on) { arm_when_ready_ = on; }

  // Refuses non-finite or absurd set-points (counted); the last valid one stays in force.
  bool accept_setpoint(const control::Reference& reference, uint64_t now_ns);
  // The same check without taking the set-point (for a source that is not in command): counted too.
  bool admit_setpoint(const control::Reference& reference);
  // A mocap sample. Rejected (counted, age not refreshed) when not tracked or not finite; while
  // Flying with detect_frozen_pose, one bit-identical to the previous valid pose is counted in
  // poses_frozen() and does not refresh the age either. Returns whether the position loop ran
  // (Idle/Flying with a set-point known; never in Failsafe).
  bool on_pose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
               const Eigen::Vector3d& velocity, bool tracking_valid, uint64_t stamp_ns, uint64_t now_ns);
  // An IMU sample: refreshes the IMU age, runs check(), returns the command to send. Idle/Flying:
  // the law (zero while no position-loop output exists); Failsafe: the descent, or zero once
  // landed or after an IMU loss. std::nullopt for a non-finite sample (counted, age not
  // refreshed): send nothing, so the vehicle keeps its last command until its own timeout.
  // `accel_body`, the IMU's specific force [m/s^2] if it has one, feeds the descent's dead
  // reckoning; without it the reckoning uses the thrust this core commanded.
  std::optional<control::AttitudeLoopOutput> on_attitude(
      const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body, uint64_t now_ns,
      const std::optional<Eigen::Vector3d>& accel_body = {});
  // Evaluates the ages (and the descent's touchdown); true when the mode, its reason or
  // pose_late() changed.
  // Called from on_attitude, and by the service on a timer so a silent IMU is noticed.
  bool check(uint64_t now_ns);

  // Pose, IMU and set-point all known and within their timeouts.
  bool inputs_fresh(uint64_t now_ns) const;

  Mode mode() const { return mode_; }
  // "" while flying normally; otherwise why not (fits the IDL's string<160>).
  const std::string& mode_reason() const { return reason_; }
  bool landed() const { return landed_; }
  // Flying, and the last fresh pose is older than pose_late_s (as of the last check()).
  bool pose_late() const { return pose_late_; }
  // Failsafe because the IMU went silent: the service then sends nothing at all, so the vehicle's
  // own timeout cuts the motors and disarms it, even if samples come back.
  bool imu_lost() const {
    return mode_ == Mode::Failsafe && cause_ == Cause::ImuLost;
  }  // the failsafe descent has finished: motors off

  uint64_t setpoints_rejected() const { return setpoints_rejected_; }
  uint64_t poses_rejected() const { return poses_rejected_; }
  uint64_t poses_frozen() const { return poses_frozen_; }
  uint64_t imu_rejected() const { return imu_rejected_; }
  const control::PositionLoopOutput& position_output() const { return pbc_.position_output(); }
  // The latest command returned by on_attitude (its attitude_error is 2 ln(q (x) q_d*)).
  const control::AttitudeLoopOutput& last_attitude_output() const { return last_output_; }
  const control::Reference& reference() const { return reference_; }
  const FailsafeConfig& failsafe_config() const { return failsafe_; }

 private:
  enum class Cause : uint8_t { None, PoseLost, ImuLost };
  struct Pose {
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation;
    Eigen::Vector3d velocity;
    uint64_t stamp_ns;
  };

  bool auto_arm_due(uint64_t now_ns) const;
  void enter_flying(uint64_t now_ns);
  void enter_failsafe(Cause cause, const std::string& reason);
  void run_position_loop(const Pose& pose);
  void dead_reckon(uint64_t now_ns);
  control::AttitudeLoopOutput descent(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body) const;
  std::string stale_inputs(uint64_t now_ns) const;

  control::PbcController pbc_;
  FailsafeConfig failsafe_;
  uint64_t pose_limit_ns_, imu_limit_ns_, setpoint_limit_ns_;  // the timeouts above
  uint64_t pose_late_ns_;
  bool pose_late_ = false;
  Mode mode_ = Mode::Idle;
  Cause cause_ = Cause::None;
  std::string reason_ = "not armed";
  bool arm_when_ready_ = false;
  bool landed_ = false;
  bool setpoint_stale_ = false;
  uint64_t flying_since_ns_ = 0;

  control::Reference reference_;
  std::optional<uint64_t> setpoint_fresh_ns_;

  std::optional<Pose> last_pose_;  // the last valid, not frozen one
  std::optional<uint64_t> pose_fresh_ns_;
  bool pose_fed_ = false;  // the position loop has run on last_pose_
  bool have_position_output_ = false;
  uint64_t poses_rejected_since_fresh_ = 0, poses_frozen_since_fresh_ = 0;  // for the failsafe reason

  std::optional<uint64_t> imu_fresh_ns_;
  Eigen::Quaterniond last_q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d last_omega_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_accel_ = Eigen::Vector3d::Zero();
  // The IMU sample the last fresh pose came with, and how far from it (rad, rad/s, m/s^2) still
  // counts as not moving: rounding, far below any real IMU's noise (1e-3 m/s^2 and more).
  Eigen::Quaterniond still_q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d still_omega_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d still_accel_ = Eigen::Vector3d::Zero();
  static constexpr double kStillTolerance = 1e-9;
  // The IMU's attitude, rate or specific force moved away from the still_ sample since the last
  // fresh pose, or it gave no specific force (then a repeat is judged on the pose alone).
  bool imu_moved_since_pose_ = true;

  // Vertical dead reckoning from the last fresh pose with the accelerations commanded since.
  double z_est_ = 0.0, vz_est_ = 0.0;
  uint64_t reckoned_ns_ = 0;
  double interval_accel_z_ = 0.0;  // vertical acceleration over the interval being reckoned
  bool descent_established_ = false;
  std::optional<uint64_t> still_since_ns_;  // the descent stopped (on the ground) since then
  static constexpr uint64_t kStillForLandingNs = 500'000'000;
  // A pose this close to the ground may repeat while the thrust is at most this much of the weight.
  static constexpr double kRestingHeightM = 0.05;
  static constexpr double kRestingThrustRatio = 1.05;
  static constexpr double kDescentIntegralGain =
      3.0;                         // [1/s^2], the mass-error tests settle with it inside a 3 s descent
  double descent_integral_ = 0.0;  // integral of the vertical speed error [m]
  static constexpr uint64_t kIntegrateAfterNs = 500'000'000;
  std::optional<uint64_t> failsafe_since_ns_;
  double commanded_accel_z_ = 0.0;                             // of the last command returned
  Eigen::Quaterniond level_ = Eigen::Quaterniond::Identity();  // the descent's q_d: yaw held

  control::AttitudeLoopOutput last_output_;
  uint64_t setpoints_rejected_ = 0;
  uint64_t poses_rejected_ = 0;
  uint64_t poses_frozen_ = 0;
  uint64_t imu_rejected_ = 0;
};

}  // namespace pf::controller
