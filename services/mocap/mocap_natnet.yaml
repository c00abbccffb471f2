# pf-mocap on OptiTrack Motive (NatNet 3.0-4.1, unicast). In the shipped launch file the server is
# pf-mocap-emulator on 127.0.0.1; for a real Motive set natnet.server to its address, local_address
# to this host's address on that network, and the body names to Motive's rigid-body names.
type: natnet
clock: realtime
axes: y-up                   # Motive's default Up Axis (set z-up if Motive streams Z up)
bodies:
  - {name: quad, vehicle: 1}
velocity_cutoff_hz: 20
stale_after_s: 0.1
reconnect_period_s: 1.0
natnet:
  server: 127.0.0.1
  command_port: 1510
  local_address: 127.0.0.1
  data_port: 0
