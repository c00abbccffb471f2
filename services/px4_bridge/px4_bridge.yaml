# pf-px4-bridge configuration. The airframe constants are required (no default is right for a
# real vehicle); everything else has the default shown. README "Flying a real PX4" tells how to
# measure the constants.
release: v1.15          # PX4 firmware line: topic names and the size of every message (common/px4/release.cpp)
namespace: ""           # PX4's DDS namespace (uXRCE-DDS -n NS, or uav_N with UXRCE_DDS_NS_IDX)
airframe:               # symmetric quad-X, as PX4's CA_* parameters describe it
  arm_length_m: 0.18            # hub to rotor axis
  max_thrust_per_rotor_n: 2.5   # one rotor at full throttle
  yaw_moment_ratio_m: 0.016     # rotor drag torque / rotor thrust (PX4's CA_ROTORn_KM)
vehicle: {mass_kg: 0.4306, gravity: 9.81}  # for the hover-throttle check at start
px4: {target_system: 1, target_component: 1, source_system: 1, source_component: 1}
offboard:
  heartbeat_rate_hz: 20    # OffboardControlMode{thrust_and_torque}; PX4 needs > 2 Hz and faster than COM_OF_LOSS_T
  warmup_s: 0.5            # heartbeat streamed this long before OFFBOARD is requested
  ack_timeout_s: 0.3       # per attempt, for every VehicleCommand
  command_attempts: 3
  entry_timeout_s: 2.0     # acks in: PX4 must report armed in OFFBOARD within this
  px4_silent_after_s: 1.0  # no vehicle_status this long: the link is lost, setpoints stop
  failsafe: land           # what PX4 is asked for when passiflight's commands stop: land | hold | terminate
visual_odometry: {enabled: true, rate_hz: 50}  # pf/mocap/pose -> rt/fmu/in/vehicle_visual_odometry (EKF2 wants 30-50 Hz)
loop_rate_hz: 200          # the bridge's own loop: staleness, heartbeat, retries, status
status_period_s: 0.1       # pf/vehicle/status at least this often, and on every change
safety:                    # the vehicle base's checks, on the bridge's CLOCK_REALTIME
  command_timeout_s: 0.05
  disarm_after_stale_s: 0.5
