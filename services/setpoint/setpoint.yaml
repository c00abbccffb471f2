# pf-setpoint defaults (every key optional). CLI overrides: --clock, --mission.
source: mission
mission: square            # a shipped name (common/mission/missions/NAME.yaml) or a path
clock: lockstep
republish_period_s: 1.0    # the current set-point is re-sent this often (lockstep: simulated time)
rate_hz: 50                # realtime: how often the mission clock is checked
priority: 100              # set-point claim; the controller follows the highest fresh one (pf-joystick: 200)
