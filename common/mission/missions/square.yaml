# The paper's Section 5 scenario: a 1 m square at 1 m height, one corner every 5 s, 25 s in all.
name: paper-square
duration_s: 25
waypoints:
  - {t: 0,  position: [0, 0, 1]}
  - {t: 5,  position: [1, 0, 1]}
  - {t: 10, position: [1, 1, 1]}
  - {t: 15, position: [0, 1, 1]}
  - {t: 20, position: [0, 0, 1]}
