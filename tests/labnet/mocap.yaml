# The mocap PC of the three-host lab test.
name: lab-mocap
domain: 0
vehicle: 1
processes:
  - name: mocap
    exec: pf-mocap
    config: ../../services/mocap/mocap.yaml
    args: ["--clock", "realtime", "--profile", "lab"]
