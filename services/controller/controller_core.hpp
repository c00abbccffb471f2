#pragma once
// What the controller decides besides the law itself: which set-points are valid, when it flies.
// No DDS here: the service feeds it samples in the order they are to be processed.
#include <cstdint>

#include "control/pbc_controller.hpp"

namespace pf::controller {

enum class Mode : uint8_t { Idle = 0, Flying = 1, Failsafe = 2 };  // values of the IDL MODE_*

class ControllerCore {
 public:
  explicit ControllerCore(const control::ControllerProfile& profile);

  // Refuses non-finite or absurd set-points (counted); the last valid one stays in force.
  bool accept_setpoint(const control::Reference& reference);
  // Runs the position loop if a set-point is known; returns whether it ran.
  bool on_pose(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, bool tracking_valid, uint64_t stamp_ns);
  // Attitude loop on the latest position-loop output; zero thrust and torque while idle.
  control::AttitudeLoopOutput on_attitude(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_body);

  Mode mode() const { return mode_; }
  uint64_t setpoints_rejected() const { return setpoints_rejected_; }
  uint64_t poses_rejected() const { return poses_rejected_; }
  const control::PositionLoopOutput& position_output() const { return pbc_.position_output(); }
  const control::Reference& reference() const { return reference_; }

 private:
  control::PbcController pbc_;
  control::Reference reference_;
  bool have_reference_ = false;
  bool have_position_output_ = false;
  Mode mode_ = Mode::Idle;
  uint64_t setpoints_rejected_ = 0;
  uint64_t poses_rejected_ = 0;
};

}  // namespace pf::controller
