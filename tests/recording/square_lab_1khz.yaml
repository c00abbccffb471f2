# The lab square with the attitude loop (plant step, IMU) at 1 kHz, for the "nothing lost" test:
# every sample any process wrote must be in the logger's MCAP recording.
name: square-lab-1khz
domain: 0
vehicle: 1
vars:
  profile: lab
  noise: none
  seed: "1"
  duration: "60"
processes:
  - name: logger
    exec: pf-logger
    args: ["--format", "mcap", "--ready-topics", "pf/sim/truth,pf/vehicle/imu,pf/mocap/pose,pf/setpoint,pf/vehicle/command,pf/controller/status,pf/lockstep/clock"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "lockstep", "--profile", "${profile}"]
  - name: mocap
    exec: pf-mocap
    config: ../../services/mocap/mocap.yaml
    args: ["--clock", "lockstep", "--profile", "${profile}", "--noise", "${noise}", "--seed", "${seed}"]
  - name: setpoint
    exec: pf-setpoint
    config: ../../services/setpoint/setpoint.yaml
    args: ["--clock", "lockstep", "--mission", "square"]
  - name: plant
    exec: pf-plant
    config: ../../services/plant/plant.yaml
    required: true
    args: ["--clock", "lockstep", "--profile", "${profile}", "--noise", "${noise}", "--seed", "${seed}",
           "--attitude-rate", "1000", "--duration", "${duration}",
           "--wait-for", "pf-controller,pf-mocap,pf-setpoint,pf-logger", "--end-ack-from", "logger"]
