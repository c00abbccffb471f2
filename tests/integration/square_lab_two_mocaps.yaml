# The lab square in lockstep with a second simulated mocap system at 120 Hz (OptiTrack's usual rate) beside the 100 Hz one:
# no protocol change, only a second ack name (mocap2) in the plant's sensor list. Its frames off
# the 100 Hz grid are extra sensing rounds; the controller takes both systems' poses.
name: square-lab-two-mocaps
domain: 0
vehicle: 1
vars:
  duration: "6"
processes:
  - name: logger
    exec: pf-logger
    args: ["--format", "both", "--ready-topics", "pf/sim/truth,pf/vehicle/imu,pf/mocap/pose,pf/setpoint,pf/vehicle/command,pf/controller/status,pf/lockstep/clock"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "lockstep", "--profile", "lab"]
  - name: mocap
    exec: pf-mocap
    config: ../../services/mocap/mocap.yaml
    args: ["--clock", "lockstep", "--profile", "lab", "--noise", "paper", "--seed", "1"]
  - name: mocap2
    exec: pf-mocap
    config: ../../services/mocap/mocap.yaml
    args: ["--clock", "lockstep", "--rate", "120", "--noise", "paper", "--seed", "2", "--lockstep-node", "mocap2"]
  - name: setpoint
    exec: pf-setpoint
    config: ../../services/setpoint/setpoint.yaml
    args: ["--clock", "lockstep", "--mission", "square"]
  - name: plant
    exec: pf-plant
    config: ../../services/plant/plant.yaml
    required: true
    args: ["--clock", "lockstep", "--profile", "lab", "--duration", "${duration}",
           "--sensors", "mocap,mocap2,setpoint",
           "--wait-for", "pf-controller,pf-mocap,pf-mocap2,pf-setpoint,pf-logger", "--end-ack-from", "logger"]
