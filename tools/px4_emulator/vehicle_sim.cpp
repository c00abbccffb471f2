#include "px4_emulator/vehicle_sim.hpp"

#include <algorithm>
#include <cmath>

namespace pf::px4emu {
namespace {

sim::PlantConfig plant_config(const VehicleSimConfig& c) {
  sim::PlantConfig p;
  p.vehicle = c.vehicle;
  p.limits.enabled = false;  // the motors' envelope is the allocation's clip, not the plant's
  p.ground.enabled = true;
  p.ground.height_m = 0.0;
  p.substeps = c.substeps;
  return p;
}

sim::RigidBodyState initial_state(const VehicleSimConfig& c) {
  NedState s;
  s.position_ned = c.initial_position_ned;
  s.q_ned_frd =
      Eigen::Quaterniond(Eigen::AngleAxisd(c.initial_yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  return to_enu(s);
}

bool is_level_behaviour(Behaviour b) {
  return b == Behaviour::Land || b == Behaviour::Descend || b == Behaviour::Hold;
}

}  // namespace

Wrench level_control(const LevelControllerConfig& c, const sim::QuadrotorParams& vehicle, Behaviour behaviour,
                     const NedState& s, const LevelTarget& target) {
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // wanted, NED
  if (behaviour != Behaviour::Descend) {
    const Eigen::Vector2d v_want =
        c.position_gain * (target.position_ned.head<2>() - s.position_ned.head<2>());
    Eigen::Vector2d a = c.velocity_gain * (v_want - s.velocity_ned.head<2>());
    if (a.norm() > c.max_horizontal_accel) a *= c.max_horizontal_accel / a.norm();
    accel.head<2>() = a;
  }
  double vz_want = c.descent_speed_mps;
  if (behaviour == Behaviour::Hold) {
    vz_want = std::clamp(c.position_gain * (target.position_ned.z() - s.position_ned.z()),
                         -c.max_climb_speed_mps, c.max_climb_speed_mps);
  }
  accel.z() = c.velocity_gain * (vz_want - s.velocity_ned.z());

  // Force the rotors must produce (NED); never ask for less than 30 % of the weight, so the
  // attitude stays defined and the vehicle never flips to push down.
  Eigen::Vector3d force = vehicle.mass_kg * (accel - Eigen::Vector3d(0, 0, vehicle.gravity));
  force.z() = std::min(force.z(), -0.3 * vehicle.mass_kg * vehicle.gravity);

  // Desired attitude: body down axis against the force, nose at the held yaw.
  const Eigen::Vector3d b3 = -force.normalized();
  const Eigen::Vector3d heading(std::cos(target.yaw_rad), std::sin(target.yaw_rad), 0.0);
  const Eigen::Vector3d b2 = b3.cross(heading).normalized();
  const Eigen::Vector3d b1 = b2.cross(b3);
  Eigen::Matrix3d r_des;
  r_des << b1, b2, b3;
  const Eigen::Quaterniond q_des(r_des);

  const Eigen::Matrix3d r = s.q_ned_frd.toRotationMatrix();
  Wrench w;
  w.thrust_n = std::max(0.0, force.dot(-r.col(2)));
  Eigen::Quaterniond q_err = s.q_ned_frd.conjugate() * q_des;
  if (q_err.w() < 0) q_err.coeffs() = -q_err.coeffs();
  const Eigen::Vector3d j = vehicle.inertia_diag;  // the same diagonal in FLU and FRD (axes only flip sign)
  const Eigen::Vector3d alpha = c.attitude_gain * 2.0 * q_err.vec() - c.rate_damping * s.omega_frd;
  w.torque_frd = j.cwiseProduct(alpha) + s.omega_frd.cross(j.cwiseProduct(s.omega_frd));
  return w;
}

VehicleSim::VehicleSim(const VehicleSimConfig& config)
    : config_(config), allocator_(config.airframe), plant_(plant_config(config), initial_state(config)) {}

bool VehicleSim::landed() const {
  const NedState s = state();
  return -s.position_ned.z() <= config_.landed_max_height_m &&
         s.velocity_ned.norm() <= config_.landed_max_speed_mps;
}

StepOutcome VehicleSim::step(Commander& commander, std::uint64_t now_us, double dt) {
  StepOutcome out;
  out.behaviour = commander.behaviour();
  const NedState s = state();
  if (is_level_behaviour(out.behaviour) && out.behaviour != last_behaviour_) {
    target_.position_ned = s.position_ned;
    target_.yaw_rad = yaw_ned(s.q_ned_frd);
  }
  last_behaviour_ = out.behaviour;

  switch (out.behaviour) {
    case Behaviour::MotorsOff:
      out.allocation = allocator_.from_wrench(Wrench{});
      break;
    case Behaviour::Offboard:
      out.allocation = allocator_.from_normalized(commander.thrust_setpoint(), commander.torque_setpoint());
      break;
    default:
      out.allocation =
          allocator_.from_wrench(level_control(config_.level, config_.vehicle, out.behaviour, s, target_));
      break;
  }
  last_ = out.allocation;

  // The one frame change on the way in: FRD wrench -> FLU plant input.
  sim::ActuatorInput input;
  input.thrust = out.allocation.applied.thrust_n;  // along -z FRD = +z FLU
  input.torque_body = frd_to_flu(out.allocation.applied.torque_frd);
  out.report = plant_.step(input, dt);

  commander.tick(now_us, landed());
  return out;
}

}  // namespace pf::px4emu
