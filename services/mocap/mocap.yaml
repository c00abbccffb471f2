# pf-mocap defaults (every key optional). CLI overrides: --clock, --profile, --rate, --noise, --seed.
type: sim              # sim | mock | natnet | vrpn
clock: lockstep
profile: lab           # mocap rate = this profile's position-loop rate unless rate_hz is set
rate_hz: 0
sim:
  noise: none          # none = ideal (exact truth incl. velocity); paper = +-0.5 m, +-5 %
  seed: 1
  latency_s: 0
  dropout_probability: 0
  sleep_between_frames: true   # realtime: sleep from one frame's truth to shortly before the next's
  lockstep_promise_frames: 100 # lockstep: frames promised per ack when every frame is certain (0: ack each)
# Real systems (realtime only): which rigid body is which vehicle, and the system's axes.
bodies:                # empty: one body named vehicle<ID> for --vehicle
  - {name: vehicle1, vehicle: 1}
axes: z-up             # z-up (Vicon, Motive set to Z up) | y-up (Motive's default: p = (x, -z, y))
velocity_cutoff_hz: 20 # velocity estimate for systems without one: difference + low-pass
stale_after_s: 0.1     # a mapped body missing this long is published untracked
reconnect_period_s: 1.0
mock: {rate_hz: 100}   # bodies: [{name, position, yaw_deg}]; default: each mapped body at (0, 0, 1)
natnet:
  server: 127.0.0.1    # Motive's address (unicast)
  command_port: 1510
  local_address: 127.0.0.1
  data_port: 0         # 0: frames on the command socket, as NaturalPoint's unicast clients
vrpn:
  host: 127.0.0.1      # trackers are the body names: NAME@host
  port: 3883
replay: {file: '', rate: 1.0}  # type replay: an MCAP recording's pf/mocap/pose, paced as recorded
