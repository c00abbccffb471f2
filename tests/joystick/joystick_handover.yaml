# pf-joystick for the hand-over test: a mission commands at start.
mapping: dualshock3
start_with: mission
workspace: {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 2.0], margin: 0.2}
