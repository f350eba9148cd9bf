# Seed 000 Sec. III-C, second experiment (Fig. 3 left): AMBC follows a pitch-only reference that
# oscillates about zero pitch, so the two vertical thrusters that actuate pitch reverse twice per
# period; real thrusters (propeller lag + 5 N reversal stiction). Amplitude 8.6 deg = RefTraj1's
# pitch amplitude (the paper gives none for this run: our choice). Part of `uvtrack reproduce jhu-ambc`.
name: jhu_pitch_zero_real
description: >-
  JHU ROV, AMBC, pitch-only reference 0 deg +- 8.6 deg (needs thrust reversals), real thrusters, 600 s.
vehicle: jhu_rov
actuation_file: jhu_rov_thrusters
actuation_overrides: {dynamics: propeller_speed, reversal_threshold: 5.0}
sensors: {enabled: true}
reference:
  attitude: trajectory
  trajectory:
    # Pitch only: offset + amplitude cos(0.6 t) (RefTraj1's pitch frequency; the paper gives the
    # pitch-only frequency nowhere, so it is our choice); every other DOF held (depth 2 m).
    type: sum_of_sinusoids
    x: {terms: []}
    y: {terms: []}
    z: {offset: 2.0, terms: []}
    phi: {terms: []}
    theta: {offset: 0.0, terms: [{amplitude: 0.15009831567151233, omega: 0.6, phase: 1.5707963267948966}]}
    psi: {terms: []}
controllers:
  - name: ambc
    type: se3_ambc
    kp: 300
    kd: 100
    # Not given in the paper; below Theorem 2.1's bound for jhu_rov (0.079 with c = 1.2, see
    # docs/controllers/se3_adaptive.md) with a margin.
    epsilon: 0.05
    gains:   # Sec. III-C: gamma_m = 1000, gamma_d = 5000, gamma_g = gamma_b1 = gamma_b2 = 0.5, gamma_b3 = 10
      m: [1000, 1000, 1000, 1000, 1000, 1000]
      d: [5000, 5000, 5000, 5000, 5000, 5000]
      g: 0.5
      b: [0.5, 0.5, 10.0]
    # Fig. 3: "initial parameter estimates taken from the final values in Tables IV and V" (Table IV
    # is missing from the text; its place is taken by Table II 'Init', which the plant uses).
    initial: {from: nominal}
simulation:
  dt: 0.01
  control_period: 0.01
  duration: 600.0
  log_period: 0.05
initial_state:
  position: [0.0, 0.0, 2.0]
  attitude: [0.0, 0.15009831567151233, 0.0]
seed: 0
