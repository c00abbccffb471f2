# Sony DualShock 3 (SIXAXIS), kernel driver hid-sony (USB or Bluetooth).
# The layout depends on the kernel driver and its version: check it with `jstest /dev/input/js0`
# (Debian package `joystick`) before flying, and fix the indices here if they differ.
# hid-sony: axes 0 LX, 1 LY, 2 L2, 3 RX, 4 RY, 5 R2 (triggers rest at +1);
#   buttons 0 Cross, 1 Circle, 2 Triangle, 3 Square, 4 L1, 5 R1, 6 L2, 7 R2, 8 Select, 9 Start,
#   10 PS, 11 L3, 12 R3 (13-16 D-pad).
# "Mode 2": left stick up/yaw, right stick forward/left. A stick pushed up reads negative and
# pushed right positive, hence every axis is inverted (signs in common/joystick/mapping.hpp).
name: dualshock3
axes:
  forward: {index: 4, invert: true}  # RY
  left: {index: 3, invert: true}     # RX
  up: {index: 1, invert: true}       # LY
  yaw: {index: 0, invert: true}      # LX
# arm Start, disarm Select, kill Circle, takeoff Triangle, land Cross, source Square
buttons: {arm: 9, disarm: 8, kill: 1, takeoff: 2, land: 0, source: 3}
