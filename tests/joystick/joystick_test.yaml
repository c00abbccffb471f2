# pf-joystick in the stick-session tests: a small box so every leg of the box fixture meets a wall.
mapping: dualshock3
takeoff_height_m: 1.0
workspace: {min: [-1.0, -1.0, 0.0], max: [1.0, 1.0, 2.0], margin: 0.2}
