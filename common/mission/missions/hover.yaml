# Take off and hold (0, 0, 1).
name: hover
duration_s: 10
waypoints:
  - {t: 0, position: [0, 0, 1]}
