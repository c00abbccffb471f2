#pragma once
// Sticks to a position + yaw set-point, as Crazyswarm2's teleop does: the sticks command a
// velocity, integrated into a position that stays inside a workspace box. The controller then
// tracks a smooth trajectory (position and its velocity as feed-forward) instead of raw sticks.
//
// Frames: world ENU (z up); horizontal sticks act in the heading frame of the set-point's yaw
// (see mapping.hpp for the stick signs). No clock is read in here: the caller passes dt.
#include <Eigen/Core>
#include <optional>

#include "control/pbc_controller.hpp"

namespace pf::joystick {

struct Workspace {
  Eigen::Vector3d min{-1.5, -1.5, 0.0};  // world [m]
  Eigen::Vector3d max{1.5, 1.5, 2.0};
  double margin = 0.2;  // [m] the set-point stays `margin` inside the walls and the ceiling; the floor (min
                        // z) is the ground
};

struct StickLimits {
  double max_speed_xy = 1.0;  // [m/s] full horizontal stick (norm: a diagonal gives no more)
  double max_climb = 0.5;     // [m/s]
  double max_descent = 0.5;   // [m/s]
  double max_yaw_rate = 1.0;  // [rad/s]
  double max_accel_xy = 2.0;  // [m/s^2] on the horizontal velocity vector
  double max_accel_z = 2.0;   // [m/s^2]
};

struct StickCommand {
  double forward = 0, left = 0, up = 0, yaw = 0;  // shaped, each in [-1, 1] (clamped; non-finite reads 0)
};

class SetpointIntegrator {
 public:
  // Throws std::invalid_argument on a box with min >= max - 2 margin on any axis, a negative or
  // non-finite margin or bound, or a non-positive / non-finite limit. Until the first reset() the
  // set-point is the centre of the box, at rest, yaw 0.
  SetpointIntegrator(const StickLimits& limits, const Workspace& workspace);

  // Start (or restart after a hand-over) from a set-point: velocity zero, position clamped into
  // the shrunk box, yaw wrapped; clears the height target. A non-finite coordinate takes the box
  // centre's, a non-finite yaw reads 0.
  void reset(const Eigen::Vector3d& position, double yaw);
  // Take-off / land: move z toward `z` (clamped into the shrunk box) at max_climb / max_descent,
  // acceleration-limited, braking to arrive without overshoot; cleared once reached or by any
  // `up` stick deflection. nullopt (or a non-finite z) cancels.
  void set_height_target(std::optional<double> z);
  std::optional<double> height_target() const { return height_target_; }

  // One step of dt seconds: desired velocity = sticks x limits, horizontal in the heading frame
  // (forward along the current set-point yaw); the velocity moves toward it by at most
  // max_accel * dt per axis group (horizontal vector, vertical); near a wall the velocity toward
  // it is limited to sqrt(2 a d) (d: distance to the shrunk wall; the discrete form for steps of
  // dt, slightly below) so the set-point brakes instead of hitting it; the position is integrated and clamped
  // into the shrunk box (velocity toward a wall zeroed there); yaw integrated with the yaw rate and wrapped
  // to (-pi, pi]. Returns position, velocity (the feed-forward) and yaw. Sticks released: decelerates to a
  // stop, never jumps. dt <= 0 or non-finite: returns the current set-point unchanged.
  control::Reference step(const StickCommand& sticks, double dt);

  const control::Reference& current() const { return ref_; }
  const Workspace& workspace() const { return workspace_; }
  const StickLimits& limits() const { return limits_; }
  // The shrunk box the set-point stays in.
  const Eigen::Vector3d& lower() const { return lo_; }
  const Eigen::Vector3d& upper() const { return hi_; }

 private:
  StickLimits limits_;
  Workspace workspace_;
  Eigen::Vector3d lo_, hi_;
  control::Reference ref_;
  std::optional<double> height_target_;
};

// Wraps to (-pi, pi].
double wrap_angle(double a);

}  // namespace pf::joystick
