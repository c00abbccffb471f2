#pragma once
// The emulated vehicle below the commander: what the motors do in each behaviour (the held
// offboard setpoints through the quad-X allocation, or PX4's own level hold/descent), the
// rigid-body plant (sim::Plant, ENU/FLU: the only place the frames change), and the land
// detector. State is exposed in PX4's frames only.
#include <cstdint>
#include <optional>

#include "px4_emulator/allocation.hpp"
#include "px4_emulator/commander.hpp"
#include "px4_emulator/frames.hpp"
#include "sim/plant.hpp"

namespace pf::px4emu {

// PX4's stand-in for AUTO_LAND / DESCEND / hold: level attitude at the held yaw, horizontal
// position held where the mode began (not in DESCEND), descent at a fixed speed (hold: altitude).
struct LevelControllerConfig {
  double descent_speed_mps = 0.7;
  double position_gain = 1.0;         // [1/s] position error -> velocity
  double velocity_gain = 2.5;         // [1/s] velocity error -> acceleration
  double max_horizontal_accel = 3.0;  // [m/s^2], bounds the tilt
  double max_climb_speed_mps = 1.0;   // hold: altitude error -> vertical speed, bounded
  double attitude_gain = 100.0;       // [1/s^2]
  double rate_damping = 20.0;         // [1/s]
};

struct LevelTarget {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

// Body FRD wrench for `behaviour` (Land, Descend or Hold).
Wrench level_control(const LevelControllerConfig& c, const sim::QuadrotorParams& vehicle, Behaviour behaviour,
                     const NedState& s, const LevelTarget& target);

struct VehicleSimConfig {
  sim::QuadrotorParams vehicle;
  Airframe airframe;
  std::uint32_t substeps = 1;
  Eigen::Vector3d initial_position_ned = Eigen::Vector3d::Zero();  // down <= 0: the ground is z = 0
  double initial_yaw_deg = 90.0;  // NED heading: east, where pf-plant starts (ENU yaw 0)
  LevelControllerConfig level;
  // Land detector: this close to the ground and this slow.
  double landed_max_height_m = 0.05;
  double landed_max_speed_mps = 0.25;
};

struct StepOutcome {
  Behaviour behaviour = Behaviour::MotorsOff;
  Allocation allocation;
  sim::StepReport report;
};

class VehicleSim {
 public:
  explicit VehicleSim(const VehicleSimConfig& config);

  // Motor commands from the commander's behaviour, held over the plant step of dt that ends at
  // now_us, then commander.tick(now_us, landed) on the new state.
  StepOutcome step(Commander& commander, std::uint64_t now_us, double dt);

  NedState state() const { return to_ned(plant_.state()); }
  const sim::Plant& plant() const { return plant_; }
  bool landed() const;
  const Allocation& last_allocation() const { return last_; }

 private:
  VehicleSimConfig config_;
  QuadXAllocator allocator_;
  sim::Plant plant_;
  Behaviour last_behaviour_ = Behaviour::MotorsOff;
  LevelTarget target_;
  Allocation last_;
};

}  // namespace pf::px4emu
