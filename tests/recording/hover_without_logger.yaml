# services/launch/realtime_hover.yaml without the logger: the crash test starts (and SIGKILLs)
# its own pf-logger, so it knows the pid it kills.
name: realtime-hover-no-logger
domain: 0
vehicle: 1
vars:
  profile: lab
  duration: "8"
# The realtime vehicle rests until an ARM: pf-vehicle-ctl arms it once it is ready (RUN_DIR/arm.log).
arm: {when: ready, timeout_s: 30}
processes:
  - name: controller
    exec: pf-controller
    args: ["--clock", "realtime", "--profile", "${profile}"]
  - name: mocap
    exec: pf-mocap
    config: ../../services/mocap/mocap.yaml
    args: ["--clock", "realtime", "--profile", "${profile}"]
  - name: setpoint
    exec: pf-setpoint
    config: ../../services/setpoint/setpoint.yaml
    args: ["--clock", "realtime", "--mission", "hover"]
  - name: plant
    exec: pf-plant
    config: ../../services/plant/plant.yaml
    required: true
    args: ["--clock", "realtime", "--profile", "${profile}", "--duration", "${duration}"]
