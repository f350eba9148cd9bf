# remus100-real-actuators (docs/studies/remus100-real-actuators.md), case `helix_current`: the
# project's REMUS scenario of the seed-003 and seed-004 controllers,
# scenarios/remus100_helix_underactuated.yaml (docs/studies/remus100_underactuated.md), unchanged
# except the vehicle (this file: remus100_fins) and a 0.1 s log period: a descending helix (radius
# 30 m, 1.5 m/s) in a 0.2 m/s current, torpedo autopilot (LOS) vs seed-003 NTSMC vs seed-004
# adaptive backstepping. The study derives the other arms with `--set vehicle=remus100_full` and
# `--set vehicle=remus100` (generalized force on surge, pitch and yaw with the REMUS limits).
name: real_actuators_helix_current
description: >-
  REMUS 100 follows a descending helix (radius 30 m, 1.5 m/s) in a 0.2 m/s current: torpedo
  autopilot (LOS) vs the seed-003 NTSMC controller vs the seed-004 adaptive backstepping controller.
vehicle: remus100_fins
environment:
  current: {type: constant, velocity: [0.0, 0.2, 0.0]}
reference:
  attitude: from_velocity
  trajectory:
    type: helix
    centre: [0.0, 30.0, 5.0]
    radius: 30.0
    omega: 0.05
    phase: -1.5707963267948966
    vertical_rate: 0.05
controllers:
  - name: autopilot_los
    type: torpedo_autopilot
    along_track_gain: 0.05
    lookahead: 15.0
    ki_z: 0.0
  - name: ntsmc
    type: ntsmc_backstepping
    # Paper's Sec. 4 gains except the heave/sway switching gains epsilon_2, epsilon_3 (0.8 -> 5):
    # the design has no adaptive term for sway and heave disturbances (f2 = f3 = 0), and the
    # current acts there through the REMUS sway damping; see the doc for the sweep.
    epsilon: [1.2, 5.0, 5.0]
    # The seed-003 design model is diagonal (eq. 2): the controller gets the diagonal of the
    # REMUS rigid-body mass matrix (the m z_g coupling terms 0.62 kg m are dropped from its
    # model, not from the plant).
    nominal_overrides:
      rigid_body:
        mass_matrix:
          - [31.029, 0, 0, 0, 0, 0]
          - [0, 31.029, 0, 0, 0, 0]
          - [0, 0, 31.029, 0, 0, 0]
          - [0, 0, 0, 0.12443, 0, 0]
          - [0, 0, 0, 0, 4.0402, 0]
          - [0, 0, 0, 0, 0, 4.0278]
  - name: backstepping
    type: saturated_adaptive_backstepping
    initial_fraction: 0.3
    # Same diagonal design model as for ntsmc (eq. 2 of seed 004 is diagonal too).
    nominal_overrides:
      rigid_body:
        mass_matrix:
          - [31.029, 0, 0, 0, 0, 0]
          - [0, 31.029, 0, 0, 0, 0]
          - [0, 0, 31.029, 0, 0, 0]
          - [0, 0, 0, 0.12443, 0, 0]
          - [0, 0, 0, 0, 4.0402, 0]
          - [0, 0, 0, 0, 0, 4.0278]
simulation:
  dt: 0.01
  control_period: 0.02
  log_period: 0.1
  duration: 300.0
initial_state:
  position: [0.0, 0.0, 0.0]
  velocity: [1.5, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 100.0
  settling_band: 1.0
