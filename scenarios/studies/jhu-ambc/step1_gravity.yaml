# Seed 000 Sec. II-C / III-D, two-step AMBC, step 1: identify g and b with plant model (12)
# (masses and drags held at zero) on quasi-static pitch and roll motion: pitch 0.2 rad at "34 Hz",
# roll 0.15 rad at "42 Hz" -- read as 34 mHz and 42 mHz (a 34 Hz motion is neither quasi-static
# nor within a thruster's bandwidth), i.e. omega = 2 pi 0.034 = 0.213628 and 2 pi 0.042 =
# 0.263894 rad/s; position and heading constant. Gains Sec. III-D; 90 minutes. Real thrusters, sensors on.
# Part of `uvtrack reproduce jhu-ambc`.
name: jhu_step1_gravity
description: >-
  JHU ROV, two-step AMBC step 1: g and b from quasi-static pitch/roll sinusoids (34 mHz / 42 mHz),
  90 minutes, real thrusters.
vehicle: jhu_rov
actuation_file: jhu_rov_thrusters
actuation_overrides: {dynamics: propeller_speed, reversal_threshold: 5.0}
sensors: {enabled: true}
reference:
  attitude: trajectory
  trajectory:
    type: sum_of_sinusoids
    x: {terms: []}
    y: {terms: []}
    z: {offset: 2.0, terms: []}
    phi: {terms: [{amplitude: 0.15, omega: 0.26389378290154264}]}
    theta: {terms: [{amplitude: 0.2, omega: 0.21362830044410594}]}
    psi: {terms: []}
controllers:
  - name: ambc_step1
    type: se3_ambc
    kp: 300
    kd: 100
    # Not given in the paper; below Theorem 2.1's bound for jhu_rov (0.079 with c = 1.2, see
    # docs/controllers/se3_adaptive.md) with a margin.
    epsilon: 0.05
    gains: {g: 0.5, b: [0.5, 0.5, 10.0]}   # Sec. III-D; masses and drags held (plant model (12))
    # Initial g, b: the previously identified Table II 'Init' values (= the plant), which the
    # paper's Sec. III-C runs started from; the paper does not state step 1's. From g = b = 0 the
    # paper's small gamma_b3 = 10 does not get b3 anywhere near in 90 min (the study runs that too:
    # --set controllers[0].initial.g=0 --set controllers[0].initial.b=[0,0,0]).
    initial: {from: zero, g: 3.63, b: [1.017, 3.02, 300]}
simulation:
  dt: 0.01
  control_period: 0.01
  duration: 5400.0
  log_period: 1.0
initial_state:
  position: [0.0, 0.0, 2.0]
seed: 0
