# pf-plant defaults (every key optional). CLI options override --clock, --profile, --noise, --seed,
# --duration, --wait-for, --end-ack-from.
clock: lockstep
profile: lab                 # the plant steps at this controller profile's attitude rate
plant_substeps: 1            # RK4 steps per attitude period
duration_s: 25
vehicle: {mass_kg: 0.4306, gravity: 9.81, inertia_diag: [2.04016e-3, 1.56771e-3, 3.51779e-3]}
actuator_limits: {enabled: false, max_thrust_n: 10, max_torque_nm: 1}
initial: {position: [0, 0, 0], rpy_deg: [0, 0, 0]}
noise: none                  # IMU noise (the paper's +-5 % on orientation and body rate)
seed: 1
lockstep:
  sensors: [mocap, setpoint]             # peers asked to sample (and ack) where their lookahead allows
  lookahead: true                        # skip the sensing phase where no sensor's lookahead allows a sample
  wait_for: [pf-controller, pf-mocap, pf-setpoint]
  end_ack_from: []                       # e.g. [logger]: it confirms the END once it holds everything
  recorder_window_steps: 128             # never run further ahead of end_ack_from's progress acks (0: off)
  arm_at_start: true                     # arm at the first command the controller sends ready (deterministic)
  start_timeout_s: 60
  step_timeout_s: 20
realtime:
  wait_for: []                           # READY before the first step (e.g. [pf-logger]); none: a vehicle waits for nobody
ground: {enabled: true, height_m: 0}   # the vehicle rests on z = height_m until thrust exceeds its weight
safety:                      # the vehicle base's checks, the same for every backend (vehicle time)
  command_timeout_s: 0.05    # a command answering an older state is refused; none accepted for this long: motors cut
  command_late_s: 0          # none accepted for this long: commands_late in the status (0: 2.5 command periods)
  disarm_after_stale_s: 0.5  # commands stale this long: disarmed, a new ARM is needed
status_period_s: 0.1         # pf/vehicle/status at least this often, and on every change
