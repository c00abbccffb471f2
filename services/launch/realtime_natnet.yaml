# A realtime flight whose mocap goes through the real NatNet (OptiTrack Motive) wire protocol: pf-mocap-emulator
# serves the plant's truth on 127.0.0.1 (y-up axes), pf-mocap reads it back (services/mocap/mocap_natnet.yaml).
#   tools/launch services/launch/realtime_natnet.yaml [--var mission=square] [--var duration=35]
name: realtime-natnet
domain: 0
vehicle: 1
vars:
  profile: lab
  duration: "15"
  mission: hover
arm: {when: ready, timeout_s: 30}
processes:
  - name: logger
    exec: pf-logger
    args: ["--clock", "realtime"]
  - name: emulator
    exec: pf-mocap-emulator
    args: ["natnet", "--axes", "y-up", "--body", "quad:1"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "realtime", "--profile", "${profile}"]
  - name: mocap
    exec: pf-mocap
    config: ../mocap/mocap_natnet.yaml
    args: ["--clock", "realtime"]
  - name: setpoint
    exec: pf-setpoint
    config: ../setpoint/setpoint.yaml
    args: ["--clock", "realtime", "--mission", "${mission}"]
  - name: plant
    exec: pf-plant
    config: ../plant/plant.yaml
    required: true
    args: ["--clock", "realtime", "--profile", "${profile}", "--duration", "${duration}"]
