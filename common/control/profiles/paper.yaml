# The paper's controller (Guerrero-Sanchez et al. 2017, Section 5), unchanged: its gains, no limits,
# omega_d = d/dt(2 ln q_d), f_th = |F_u|.
# The paper simulated in continuous time. Sampled with a zero-order hold, the rotational damping
# alone needs T * K_vr / J_y < 2, i.e. an attitude loop above ~3.2 kHz: run this profile at 4 kHz or
# faster (lockstep simulation), never on real hardware rates.
name: paper
vehicle: {mass_kg: 0.4306, gravity: 9.81, inertia_diag: [2.04016e-3, 1.56771e-3, 3.51779e-3]}
rates: {attitude_hz: 4000, position_hz: 4000}
gains: {k_pt: 5, k_vt: 4, k_pr: 50, k_vr: 10}
omega_desired: derivative
thrust_law: norm
short_way: true
limits: {enabled: false}
