# tools/bench-latency's flight: the realtime hover of services/launch/realtime_hover.yaml with the
# plant stepping at ${rate} Hz, the recorder on, and the control path (controller, plant) given
# the real-time scheduling of ${rt_priority} / ${rt_lock} (empty: the default scheduler).
name: bench-latency
domain: 0
vehicle: 1
vars:
  profile: lab
  rate: "1000"
  duration: "60"
  mission: hover
  rt_priority: ""
  rt_lock: ""
arm: {when: ready, timeout_s: 30}
processes:
  - name: logger
    exec: pf-logger
    # READY once it reads every flight topic; the plant waits for that, so the recording holds the
    # flight from the plant's first sample.
    args: ["--clock", "realtime", "--format", "mcap",
           "--ready-topics", "pf/sim/truth,pf/vehicle/imu,pf/vehicle/status,pf/vehicle/command,pf/controller/status,pf/mocap/pose,pf/setpoint"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "realtime", "--profile", "${profile}"]
    env: {PF_RT_FIFO_PRIORITY: "${rt_priority}", PF_RT_LOCK_MEMORY: "${rt_lock}"}
  - name: mocap
    exec: pf-mocap
    config: ../../services/mocap/mocap.yaml
    args: ["--clock", "realtime", "--profile", "${profile}"]
  - name: setpoint
    exec: pf-setpoint
    config: ../../services/setpoint/setpoint.yaml
    args: ["--clock", "realtime", "--mission", "${mission}"]
  - name: plant
    exec: pf-plant
    config: ../../services/plant/plant.yaml
    required: true
    args: ["--clock", "realtime", "--profile", "${profile}", "--attitude-rate", "${rate}", "--duration", "${duration}",
           "--wait-for", "pf-logger,pf-controller,pf-mocap"]
    env: {PF_RT_FIFO_PRIORITY: "${rt_priority}", PF_RT_LOCK_MEMORY: "${rt_lock}"}
