# The ground station of the three-host lab test: discovery server, recorder, controller, set-points,
# and the ARM once the vehicle is ready.
name: lab-ground
domain: 0
vehicle: 1
vars:
  mission: hover
arm: {when: ready, timeout_s: 60}
processes:
  - name: discovery
    exec: pf-discovery
  - name: logger
    exec: pf-logger
    args: ["--clock", "realtime", "--format", "mcap"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "realtime", "--profile", "lab"]
  - name: setpoint
    exec: pf-setpoint
    config: ../../services/setpoint/setpoint.yaml
    args: ["--clock", "realtime", "--mission", "${mission}"]
