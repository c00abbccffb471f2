# Fly the simulated vehicle with a gamepad, in realtime: the sticks command velocity, climb and yaw
# rate (services/joystick/joystick.yaml), START arms, TRIANGLE takes off, CROSS lands, SELECT
# disarms, CIRCLE kills (DualShock 3 layout; pick yours with --var mapping=xbox).
#   tools/launch services/launch/realtime_joystick.yaml [--var device=/dev/input/js0] [--var duration=120]
# Without a gamepad, a scripted session through a FIFO:
#   mkfifo /tmp/js0
#   tools/launch services/launch/realtime_joystick.yaml --var device=/tmp/js0 &
#   build/bin/pf-joystick-emulate --fifo /tmp/js0 --script tests/joystick/fixtures/box.yaml
name: realtime-joystick
domain: 0
vehicle: 1
vars:
  profile: lab
  duration: "60"
  device: auto
  mapping: dualshock3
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
  - name: joystick
    exec: pf-joystick
    config: ../joystick/joystick.yaml
    args: ["--device", "${device}", "--mapping", "${mapping}"]
  - name: plant
    exec: pf-plant
    config: ../plant/plant.yaml
    required: true
    args: ["--clock", "realtime", "--profile", "${profile}", "--duration", "${duration}"]
