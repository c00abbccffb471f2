# The realtime hover on three hosts of a lab network: the mocap PC (the second discovery server),
# the ground station (the first discovery server, recorder, controller, set-points, ARM) and the
# vehicle. Two servers, so that discovery outlives the loss of either. Start each host's share there:
#   pf-launch services/launch/lab_hover.yaml --host ground    (on the ground station)
#   pf-launch services/launch/lab_hover.yaml --host mocap     (on the mocap PC)
#   pf-launch services/launch/lab_hover.yaml --host vehicle   (on the vehicle's computer)
# The default addresses are those of tools/labnet's namespaces (tools/labnet up, then each
# command through tools/labnet exec HOST --); give a real lab's with --var ground_addr=... .
# --var network=loopback runs the same split on one machine.
name: lab-hover
domain: 0
vehicle: 1
vars:
  network: lab
  mocap_addr: 10.77.0.1
  ground_addr: 10.77.0.2
  vehicle_addr: 10.77.0.3
  discovery_port: "11811"
  mission: hover
  duration: "60"
  controller_config: ../controller/controller.yaml
network:
  kind: ${network}
  discovery: ["${ground_addr}:${discovery_port}", "${mocap_addr}:${discovery_port}"]
  hosts: {mocap: "${mocap_addr}", ground: "${ground_addr}", vehicle: "${vehicle_addr}"}
arm: {when: ready, timeout_s: 60, host: ground}
processes:
  - name: discovery
    host: ground
    exec: pf-discovery
    # Matches already made survive its loss; a respawned server lets newcomers in again.
    respawn: true
    respawn_max: 100
  - name: logger
    host: ground
    exec: pf-logger
    args: ["--clock", "realtime", "--format", "both"]
  - name: controller
    host: ground
    exec: pf-controller
    config: ${controller_config}
    args: ["--clock", "realtime", "--profile", "lab"]
  - name: setpoint
    host: ground
    exec: pf-setpoint
    config: ../setpoint/setpoint.yaml
    args: ["--clock", "realtime", "--mission", "${mission}"]
  - name: discovery2
    host: mocap
    exec: pf-discovery
    args: ["--id", "1"]
    respawn: true
    respawn_max: 100
  - name: mocap
    host: mocap
    exec: pf-mocap
    config: ../mocap/mocap.yaml
    args: ["--clock", "realtime", "--profile", "lab"]
  - name: plant
    host: vehicle
    exec: pf-plant
    config: ../plant/plant.yaml
    required: true
    args: ["--clock", "realtime", "--profile", "lab", "--duration", "${duration}"]
