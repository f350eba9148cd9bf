# Seed 000 Sec. III-D, Fig. 4: the converged two-step AMBC against a PDC with the same
# k_p = 300, k_d = 100 on RefTraj1. The AMBC continues the step-2 adaptation (g, b held) from
# initial estimates that `uvtrack reproduce jhu-ambc` sets to step 2's final estimates (the
# values below are Table V / Table II 'Init', i.e. the truth, as a stand-alone default). 900 s =
# one of the paper's 15-minute MNE windows; the PDC's MNE uses the last 600 s (the paper's
# "10 minutes of data"). Real thrusters, sensors on.
name: jhu_converged_vs_pdc
description: >-
  JHU ROV on RefTraj1: converged two-step AMBC vs PDC (k_p = 300, k_d = 100), 15 minutes, real
  thrusters.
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
  - name: ambc_converged
    type: se3_ambc
    kp: 300
    kd: 100
    # Not given in the paper; below Theorem 2.1's bound for jhu_rov (0.079 with c = 1.2, see
    # docs/controllers/se3_adaptive.md) with a margin.
    epsilon: 0.05
    gains: {m: [1000, 1000, 1000, 1000, 1000, 1000], d: [5000, 5000, 5000, 5000, 5000, 5000], g: 0, b: [0, 0, 0]}
    initial: {from: nominal}
  - name: pdc
    type: se3_pd
    kp: 300
    kd: 100
simulation:
  dt: 0.01
  control_period: 0.01
  duration: 900.0
  log_period: 0.5
initial_state:
  position: [0.5, 0.5, 2.3]
  attitude: [0.12042771838760873, 0.15009831567151233, 2.356194490192345]
seed: 0
