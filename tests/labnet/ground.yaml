# The ground station of the three-host lab test: recorder, controller, set-points, and the ARM
# once the vehicle is ready. On the lab network the test starts pf-discovery beside it.
name: lab-ground
domain: 0
vehicle: 1
vars:
  mission: hover
arm: {when: ready, timeout_s: 60}
processes:
  - name: logger
    exec: pf-logger
    args: ["--clock", "realtime", "--format", "both"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "realtime", "--profile", "lab"]
  - name: setpoint
    exec: pf-setpoint
    config: ../../services/setpoint/setpoint.yaml
    args: ["--clock", "realtime", "--mission", "${mission}"]
