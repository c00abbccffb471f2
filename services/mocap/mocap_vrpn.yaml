# pf-mocap on a VRPN tracker server (Motive, Vicon Tracker, Qualisys). Trackers are the body names
# (NAME@host). In the shipped launch file the server is pf-mocap-emulator on 127.0.0.1.
type: vrpn
clock: realtime
axes: z-up
bodies:
  - {name: quad, vehicle: 1}
velocity_cutoff_hz: 20
stale_after_s: 0.1
reconnect_period_s: 1.0
vrpn:
  host: 127.0.0.1
  port: 3883
