# pf-px4-emulator defaults (every key optional; this file states the built-in values).
# CLI options override: --namespace, --release, --duration.
release: v1.15            # px4_msgs layouts on the wire: v1.15 | v1.14 (1.14: 14 B OffboardControlMode, 71 B status)
namespace: ""             # PX4 client namespace: topics rt/<namespace>/fmu/...; "" = rt/fmu/...
system_id: 1              # MAV_SYS_ID: VehicleCommand must target it (target_system), else no ack
component_id: 1           # target_component must be this or 0
params:                   # PX4 parameters, on the emulator's clock (CLOCK_REALTIME, receive times)
  COM_OF_LOSS_T: 1.0      # [s] offboard signal lost once the last OffboardControlMode with a true flag is this old
  COM_DISARM_LAND: 2.0    # [s] auto-disarm after landing (after a takeoff); <= 0 never
  COM_DISARM_PRFLT: 10.0  # [s] auto-disarm when armed without taking off; <= 0 never
failsafe_action: land     # offboard loss while armed in OFFBOARD: land (AUTO_LAND 18) | hold (AUTO_LOITER 4) |
                          # descend (DESCEND 12) | terminate (TERMINATION 13) | disarm
boot_nav_state: posctl    # nav_state at start and after an offboard loss while disarmed: posctl | auto_loiter
rates:
  rate_hz: 500            # physics step and pf/sim/truth rate (the lab profile's attitude rate)
  status_rate_hz: 10      # rt/fmu/out/vehicle_status, plus one at once on every arming/nav_state/failsafe change
  odometry_rate_hz: 0     # rt/fmu/out/vehicle_odometry; 0 = rate_hz
  attitude_rate_hz: 50    # rt/fmu/out/vehicle_attitude
  report_period_s: 0.5    # --report FILE rewritten this often
airframe:                 # quad-X allocation: T = -thrust_z 4 T_max, tau_xy = n 2 d T_max, tau_z = n 4 k_m T_max
  arm_length_m: 0.18      # d, hub to rotor axis
  rotor_max_thrust_n: 2.5 # T_max per rotor at u = 1 (4 rotors: 10 N, the lab profile's thrust limit)
  yaw_moment_ratio_m: 0.016  # k_m, rotor drag torque per newton of thrust
vehicle: {mass_kg: 0.4306, gravity: 9.81, inertia_diag: [2.04016e-3, 1.56771e-3, 3.51779e-3]}  # as pf-plant
plant_substeps: 1         # RK4 substeps per physics step
initial:
  position_ned: [0, 0, 0] # [m] start position (NED; down <= 0, the ground is at 0)
  yaw_deg: 90             # start heading (NED: 0 = north, 90 = east, where pf-plant starts: ENU yaw 0)
auto_land:                # PX4's own level controller in AUTO_LAND / DESCEND / hold modes
  descent_speed_mps: 0.7  # downwards
  position_gain: 1.0      # [1/s] position error -> velocity (horizontal hold; hold: altitude too)
  velocity_gain: 2.5      # [1/s] velocity error -> acceleration
  max_horizontal_accel: 3.0  # [m/s^2] bounds the tilt
  max_climb_speed_mps: 1.0   # hold: bound on the altitude correction
  attitude_gain: 100.0    # [1/s^2] attitude error -> angular acceleration
  rate_damping: 20.0      # [1/s]
land_detector:            # landed = this close to the ground and this slow
  max_height_m: 0.05
  max_speed_mps: 0.25
duration_s: 0             # stop after this long; 0 = until SIGINT/SIGTERM
