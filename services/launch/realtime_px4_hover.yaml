# A realtime hover flown through PX4's own DDS interface: pf-controller's commands go through
# pf-px4-bridge (thrust and torque offboard, normalised with the airframe in px4_bridge.yaml) to
# pf-px4-emulator, which plays PX4's commander and flies the plant in PX4's frames. For a real
# vehicle, replace the emulator by the Micro XRCE-DDS Agent and the drone (README "Flying a real PX4").
#   tools/launch services/launch/realtime_px4_hover.yaml [--var duration=12]
name: realtime-px4-hover
domain: 0
vehicle: 1
vars:
  profile: lab
  duration: "12"
  mission: hover
# pf-vehicle-ctl arms once the bridge says armable; the bridge then asks PX4 for OFFBOARD and ARM.
arm: {when: ready, timeout_s: 30}
processes:
  - name: logger
    exec: pf-logger
    args: ["--clock", "realtime"]
  - name: controller
    exec: pf-controller
    args: ["--clock", "realtime", "--profile", "${profile}"]
  - name: mocap
    exec: pf-mocap
    config: ../mocap/mocap.yaml
    args: ["--clock", "realtime", "--profile", "${profile}"]
  - name: setpoint
    exec: pf-setpoint
    config: ../setpoint/setpoint.yaml
    args: ["--clock", "realtime", "--mission", "${mission}"]
  - name: bridge
    exec: pf-px4-bridge
    config: ../px4_bridge/px4_bridge.yaml
  - name: px4
    exec: pf-px4-emulator
    config: ../../tools/px4_emulator/px4_emulator.yaml
    required: true
    args: ["--duration", "${duration}"]
