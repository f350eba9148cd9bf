# remus100-real-actuators (docs/studies/remus100-real-actuators.md), case `cosine`: the seed-003
# cosine trajectory of Jiang, Guo, Yu (2018), eq. (35), x = t, y = 100 cos(0.01 t),
# z = 100 - 100 cos(0.01 t) (scenarios/studies/underactuated-ntsmc/cosine.yaml), scaled to REMUS
# speed: every position multiplied by sigma = 1.1 about the paper's origin with the time axis kept
# (its mean path speed, 1.39 m/s in the paper, becomes 1.53 m/s; the speed varies between 1.1 and
# 1.91 m/s; angles and slopes stay the paper's: up to 35.3 deg of pitch). Vehicle start
# (0, 100, 30) * 1.1 at rest. No disturbance and no perturbation (as spiral.yaml). Controller
# settings: the project's REMUS tuning of scenarios/remus100_helix_underactuated.yaml.
#
# This file is the `remus100_fins` arm; the study derives the others with `--set vehicle=...`.
name: real_actuators_cosine
description: >-
  Seed-003 cosine trajectory (eq. 35) scaled x1.1 to REMUS speed, REMUS 100 from rest: the
  seed-003 virtual-velocity + adaptive NTSMC controller with tanh and with sign().
vehicle: remus100_fins
reference:
  attitude: from_velocity
  trajectory:
    type: cosine_path
    offset: [0.0, 0.0, 110.0]
    velocity: [1.1, 0.0, 0.0]
    amplitude: [0.0, 110.0, -110.0]
    omega: 0.01
controllers:
  - name: ntsmc_tanh
    type: ntsmc_backstepping
    epsilon: [1.2, 5.0, 5.0]
    nominal_overrides:
      rigid_body:
        mass_matrix:
          - [31.029, 0, 0, 0, 0, 0]
          - [0, 31.029, 0, 0, 0, 0]
          - [0, 0, 31.029, 0, 0, 0]
          - [0, 0, 0, 0.12443, 0, 0]
          - [0, 0, 0, 0, 4.0402, 0]
          - [0, 0, 0, 0, 0, 4.0278]
  - name: ntsmc_sign
    type: ntsmc_backstepping
    use_sign: true
    epsilon: [1.2, 5.0, 5.0]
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
  position: [0.0, 110.0, 33.0]
seed: 3
metrics:
  t_from: 100.0
  settling_band: 0.5
