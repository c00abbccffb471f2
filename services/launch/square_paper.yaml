# The paper's Section 5 square flown by the five processes in lockstep with the paper's profile (attitude and position 4 kHz: its gains need > 3.2 kHz).
#   tools/launch services/launch/square_paper.yaml [--var noise=paper] [--var seed=N] [--domain N]
# The plant starts the clock once every other process reports READY and ends the run after 25 s
# simulated, once the logger has confirmed it holds every sample; the launcher then stops the rest.
# Without the recorder (tools/bench-stack --recorder off):
#   --omit logger --var plant_waits_for=pf-controller,pf-mocap,pf-setpoint --var end_ack_from=
name: square-paper
domain: 0
vehicle: 1
vars:
  profile: paper
  noise: none        # none = ideal measurements; paper = the paper's uniform noise
  seed: "1"
  duration: "25"
  lookahead: "on"    # off: a sensing round at every step (for tools/bench-stack's comparison)
  plant_waits_for: pf-controller,pf-mocap,pf-setpoint,pf-logger   # READY before the first step
  end_ack_from: logger   # confirms the END once it holds everything, and paces the plant (empty: none)
processes:
  - name: logger
    exec: pf-logger
    # CSV files in RUN_DIR/logger and the whole flight in RUN_DIR/recording.mcap
    args: ["--format", "both", "--ready-topics", "pf/sim/truth,pf/vehicle/imu,pf/mocap/pose,pf/setpoint,pf/vehicle/command,pf/controller/status,pf/lockstep/clock"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "lockstep", "--profile", "${profile}"]
  - name: mocap
    exec: pf-mocap
    config: ../mocap/mocap.yaml
    args: ["--clock", "lockstep", "--profile", "${profile}", "--noise", "${noise}", "--seed", "${seed}"]
  - name: setpoint
    exec: pf-setpoint
    config: ../setpoint/setpoint.yaml
    args: ["--clock", "lockstep", "--mission", "square"]
  - name: plant
    exec: pf-plant
    config: ../plant/plant.yaml
    required: true
    args: ["--clock", "lockstep", "--profile", "${profile}", "--noise", "${noise}", "--seed", "${seed}",
           "--duration", "${duration}", "--wait-for", "${plant_waits_for}",
           "--end-ack-from", "${end_ack_from}", "--lookahead", "${lookahead}"]
