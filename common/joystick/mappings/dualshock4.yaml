# Sony DualShock 4, kernel driver hid-sony (hid-playstation on newer kernels may differ).
# The layout depends on the kernel driver and its version: check it with `jstest /dev/input/js0`
# (Debian package `joystick`) before flying, and fix the indices here if they differ.
# Assumed: axes 0 LX, 1 LY, 2 L2, 3 RX, 4 RY, 5 R2;
#   buttons 0 Cross, 1 Circle, 2 Triangle, 3 Square, 4 L1, 5 R1, 6 L2, 7 R2, 8 Share, 9 Options,
#   10 PS, 11 L3, 12 R3.
# "Mode 2": left stick up/yaw, right stick forward/left. A stick pushed up reads negative and
# pushed right positive, hence every axis is inverted (signs in common/joystick/mapping.hpp).
name: dualshock4
axes:
  forward: {index: 4, invert: true}  # RY
  left: {index: 3, invert: true}     # RX
  up: {index: 1, invert: true}       # LY
  yaw: {index: 0, invert: true}      # LX
# arm Options, disarm Share, kill Circle, takeoff Triangle, land Cross, source Square
buttons: {arm: 9, disarm: 8, kill: 1, takeoff: 2, land: 0, source: 3}
