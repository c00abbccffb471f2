# pf-mocap defaults (every key optional). CLI overrides: --clock, --profile, --rate, --noise, --seed.
backend: sim
clock: lockstep
profile: lab           # mocap rate = this profile's position-loop rate unless rate_hz is set
rate_hz: 0
sim:
  noise: none          # none = ideal (exact truth incl. velocity); paper = +-0.5 m, +-5 %
  seed: 1
  latency_s: 0
  dropout_probability: 0
