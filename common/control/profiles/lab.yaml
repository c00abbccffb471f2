# Gains for real loop rates: attitude 500 Hz, position 100 Hz (a mocap rate), with limits.
# Why these numbers (scan of K_pr, K_vr and the torque limit with pf-reproduce's loop, 500/100 Hz):
#   * K_pt and K_vt are the paper's: the translational behaviour (and so the IAE) stays the paper's.
#   * The attitude loop has a slow pole near 2 K_pr / K_vr and a fast pole near K_vr / J. The
#     paper's gains put the fast pole at K_vr / J_y = 6400 rad/s, which needs T K_vr / J_y < 2,
#     i.e. > 3.2 kHz. K_vr = 0.5 puts it at 319 rad/s: T K_vr / J_y = 0.64 at 500 Hz, a wide margin.
#   * omega_d = 0: differencing q_d at 100 Hz turns every set-point step (and measurement noise)
#     into a torque spike far beyond any motor; without the feed-forward the attitude lags a little
#     more, which K_pr / K_vr = 8 (slow pole 16 rad/s, paper: 10) makes up for. With K_pr/K_vr = 5
#     (K_pr = 2, K_vr = 0.4) the z IAE was 5.7 % above the paper profile's; with 8 it is 2.9 %.
#   * Limits a 0.43 kg vehicle can honour: thrust within [0, 10] N (~2.4 g), tilt <= 60 deg,
#     torque <= 1 N m per axis (the paper's gains command tens of thousands of N m at a step).
#     f_th = F_u . body z, so a vehicle tilted away from F_u does not push hard the wrong way.
name: lab
vehicle: {mass_kg: 0.4306, gravity: 9.81, inertia_diag: [2.04016e-3, 1.56771e-3, 3.51779e-3]}
rates: {attitude_hz: 500, position_hz: 100}
gains: {k_pt: 5, k_vt: 4, k_pr: 4, k_vr: 0.5}
omega_desired: zero
thrust_law: body_z_projection
short_way: true
limits: {enabled: true, min_thrust_n: 0, max_thrust_n: 10, max_tilt_deg: 60, max_torque_nm: 1.0}
