# The vehicle of the three-host lab test: the simulated plant, which ends the run.
name: lab-vehicle
domain: 0
vehicle: 1
vars:
  duration: "20"
processes:
  - name: plant
    exec: pf-plant
    config: ../../services/plant/plant.yaml
    required: true
    args: ["--clock", "realtime", "--profile", "lab", "--duration", "${duration}"]
