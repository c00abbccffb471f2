# A real-time flight: the plant steps on the wall clock and never waits, as a drone would; the
# controller answers each IMU sample as it comes. Hover at (0, 0, 1) with the lab profile.
#   tools/launch services/launch/realtime_hover.yaml [--var duration=30]
name: realtime-hover
domain: 0
vehicle: 1
vars:
  profile: lab
  duration: "12"
  mission: hover
# The realtime vehicle rests until an ARM: pf-vehicle-ctl arms it once it is ready (RUN_DIR/arm.log).
arm: {when: ready, timeout_s: 30}
processes:
  - name: logger
    exec: pf-logger
    args: ["--clock", "realtime"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "realtime", "--profile", "${profile}"]
  - name: mocap
    exec: pf-mocap
    config: ../mocap/mocap.yaml
    args: ["--clock", "realtime", "--profile", "${profile}"]
  - name: setpoint
    exec: pf-setpoint
    config: ../setpoint/setpoint.yaml
    args: ["--clock", "realtime", "--mission", "${mission}"]
  - name: plant
    exec: pf-plant
    config: ../plant/plant.yaml
    required: true
    args: ["--clock", "realtime", "--profile", "${profile}", "--duration", "${duration}"]
