# pf-joystick defaults (every key optional). CLI overrides: --device, --mapping.
device: auto                 # /dev/input/jsN, a FIFO of js_event records, or auto: the first /dev/input/jsN
mapping: dualshock3          # dualshock3 | dualshock4 | xbox | a YAML file (check yours with jstest)
rate_hz: 50                  # set-points per second
reconnect_period_s: 0.5      # how often a missing gamepad is looked for
silence_timeout_s: 0         # 0: silence is not loss (the joystick API reports changes only)
priority: 200                # set-point claim: above a mission's 100, so the sticks win
start_with: joystick         # joystick | mission: who commands at start
takeover_on_stick: true      # a stick moved while the mission commands takes command at once
takeoff_height_m: 1.0        # world z the take-off button climbs to
deadband: 0.1                # per axis, of full deflection
expo: 0.6                    # 0 linear .. 1 cubic
limits:
  max_speed_xy: 1.0          # m/s at full deflection
  max_climb: 0.5             # m/s
  max_descent: 0.5           # m/s
  max_yaw_rate: 1.0          # rad/s
  max_accel_xy: 2.0          # m/s^2
  max_accel_z: 2.0           # m/s^2
workspace:                   # the set-point never leaves this box shrunk by the margin
  min: [-1.5, -1.5, 0.0]
  max: [1.5, 1.5, 2.0]
  margin: 0.2
