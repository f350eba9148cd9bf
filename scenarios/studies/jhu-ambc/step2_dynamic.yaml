# Seed 000 Sec. II-C / III-D, two-step AMBC, step 2: masses and drags adapt from zero (Table V
# m_i(t_o) = d_i(t_o) = 0) with g and b held (gain 0) at the step-1 result, on RefTraj1, gains
# k_p = 300, gamma_m = 1000, gamma_d = 5000 (Sec. III-D) and k_d = 100: the text prints
# k_d = 1000 for this run but Fig. 4 compares this very run with a PDC "using k_p = 300 and
# k_d = 100" -- we read 100. Four and a half hours. The g, b below are Table II 'Init' (the
# truth); `uvtrack reproduce jhu-ambc` replaces them by its step-1 estimates
# (--set controllers[0].initial.g=..., controllers[0].initial.b=[...]).
name: jhu_step2_dynamic
description: >-
  JHU ROV, two-step AMBC step 2: masses and drags from zero, g and b held, RefTraj1, 4.5 hours,
  real thrusters.
vehicle: jhu_rov
actuation_file: jhu_rov_thrusters
actuation_overrides: {dynamics: propeller_speed, reversal_threshold: 5.0}
sensors: {enabled: true}
reference:
  attitude: trajectory
  trajectory:
    # Table I RefTraj1: every DOF a single cosine a cos(w t) = a sin(w t + pi/2); the depth offset
    # (2 m, mid-tank) is our choice, the paper gives none.
    type: sum_of_sinusoids
    x: {terms: [{amplitude: 0.50, omega: 0.242, phase: 1.5707963267948966}]}
    y: {terms: [{amplitude: 0.50, omega: 0.210, phase: 1.5707963267948966}]}
    z: {offset: 2.0, terms: [{amplitude: 0.30, omega: 0.185, phase: 1.5707963267948966}]}
    phi: {terms: [{amplitude: 0.12042771838760873, omega: 0.5, phase: 1.5707963267948966}]}
    theta: {terms: [{amplitude: 0.15009831567151233, omega: 0.6, phase: 1.5707963267948966}]}
    psi: {terms: [{amplitude: 2.356194490192345, omega: 0.210, phase: 1.5707963267948966}]}
controllers:
  - name: ambc_step2
    type: se3_ambc
    kp: 300
    kd: 100
    # Not given in the paper; below Theorem 2.1's bound for jhu_rov (0.079 with c = 1.2, see
    # docs/controllers/se3_adaptive.md) with a margin.
    epsilon: 0.05
    gains: {m: [1000, 1000, 1000, 1000, 1000, 1000], d: [5000, 5000, 5000, 5000, 5000, 5000], g: 0, b: [0, 0, 0]}
    initial: {from: zero, g: 3.63, b: [1.017, 3.02, 300]}
simulation:
  dt: 0.01
  control_period: 0.01
  duration: 16200.0
  log_period: 1.0
initial_state:
  position: [0.5, 0.5, 2.3]
  attitude: [0.12042771838760873, 0.15009831567151233, 2.356194490192345]
seed: 0
