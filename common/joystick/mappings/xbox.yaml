# Xbox 360 / Xbox One pads, kernel driver xpad.
# The layout depends on the kernel driver and its version: check it with `jstest /dev/input/js0`
# (Debian package `joystick`) before flying, and fix the indices here if they differ.
# xpad: axes 0 LX, 1 LY, 2 LT, 3 RX, 4 RY, 5 RT, 6 D-pad X, 7 D-pad Y;
#   buttons 0 A, 1 B, 2 X, 3 Y, 4 LB, 5 RB, 6 Back, 7 Start, 8 Guide, 9 LS, 10 RS.
# "Mode 2": left stick up/yaw, right stick forward/left. A stick pushed up reads negative and
# pushed right positive, hence every axis is inverted (signs in common/joystick/mapping.hpp).
name: xbox
axes:
  forward: {index: 4, invert: true}  # RY
  left: {index: 3, invert: true}     # RX
  up: {index: 1, invert: true}       # LY
  yaw: {index: 0, invert: true}      # LX
# arm Start, disarm Back, kill B, takeoff Y, land A, source X
buttons: {arm: 7, disarm: 6, kill: 1, takeoff: 3, land: 0, source: 2}
