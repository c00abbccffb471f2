# The lockstep hover at 1 m with one fault injected (tests/faults): each service takes its
# own --fault KIND@SECONDS (empty: none). Commands time out after 2.5 command periods here
# (plant config), so the vehicle's cut is as quick as the controller's watchdog.
name: hover-faults
vars:
  noise: none
  seed: "1"
  duration: "10"
  mocap_fault: ""
  plant_fault: ""
  controller_fault: ""
  setpoint_fault: ""
  mission: hover
  plant_config: ""
processes:
  - name: logger
    exec: pf-logger
    args: ["--format", "both", "--ready-topics", "pf/sim/truth,pf/vehicle/imu,pf/mocap/pose,pf/setpoint,pf/vehicle/command,pf/controller/status,pf/lockstep/clock,pf/vehicle/status"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "lockstep", "--profile", "lab", "--fault", "${controller_fault}"]
  - name: mocap
    exec: pf-mocap
    args: ["--clock", "lockstep", "--profile", "lab", "--noise", "${noise}", "--seed", "${seed}", "--fault", "${mocap_fault}"]
  - name: setpoint
    exec: pf-setpoint
    args: ["--clock", "lockstep", "--mission", "${mission}", "--fault", "${setpoint_fault}"]
  - name: plant
    exec: pf-plant
    config: ${plant_config}
    required: true
    args: ["--clock", "lockstep", "--profile", "lab", "--noise", "${noise}", "--seed", "${seed}",
           "--duration", "${duration}", "--wait-for", "pf-controller,pf-mocap,pf-setpoint,pf-logger",
           "--end-ack-from", "logger", "--fault", "${plant_fault}"]
