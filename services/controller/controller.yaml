# pf-controller defaults (every key optional). CLI overrides: --profile, --clock.
profile: lab
clock: lockstep
arm_at_start: true            # lockstep: armed the first time its inputs are ready (deterministic)
failsafe:
  pose_timeout_s: 0           # 0: lockstep 2.5 position-loop periods (lab: 25 ms), realtime 0.1 s
  pose_late_s: 0              # 0: 2.5 position-loop periods (lab: 25 ms): pose_late in the status, no action yet
  imu_timeout_s: 0            # 0: lockstep 2.5 attitude-loop periods (lab: 5 ms), realtime 0.05 s
  setpoint_timeout_s: 2.5     # set-point sources re-send every 1 s; after this the last one holds
  detect_frozen_pose: true    # a pose bit-identical to the previous one is not fresh while flying
  descent_speed_mps: 0.3      # pose lost: level descent at this speed on a dead-reckoned height
  descent_accel_mps2: 1.0
  vertical_gain_per_s: 3.0
  ground_z_m: 0.0
  touchdown_margin_m: 0.3     # motors off once the dead-reckoned height is this far below ground
# Several set-point sources (mission, joystick): the fresh claim of highest priority commands. When
# the owner changes, the set-point slews to the new owner's at this speed on top of the new owner's
# own, so it never jumps.
handover:
  speed_mps: 1.0
  yaw_rate_rad_s: 1.0
