# remus100-real-actuators (docs/studies/remus100-real-actuators.md), case `spiral`: the seed-003
# spiral of Jiang, Guo, Yu (2018), eq. (34), x = 100 sin(0.01 t), y = 100 cos(0.01 t), z = 0.1 t
# (scenarios/studies/underactuated-ntsmc/spiral.yaml), scaled to REMUS speed: every position
# multiplied by sigma = 1.5 about the paper's origin with the time axis kept, so the 1 m/s of the
# paper becomes 1.5 m/s (REMUS cruise speed) while angles, path slopes and angular rates stay the
# paper's: radius 150 m, omega -0.01 rad/s, descent 0.15 m/s, vehicle start (0, 95, 10) * 1.5 at
# rest. The paper's disturbance and +-10 % perturbation (sized for its 185 kg vehicle) are left out:
# the comparison is of actuators. Controller settings: the project's REMUS tuning of
# scenarios/remus100_helix_underactuated.yaml (epsilon, diagonal design model).
#
# This file is the `remus100_fins` arm (propeller and fins through the allocation); the study
# derives the other arms with `--set vehicle=remus100_full` and `--set vehicle=remus100` (both:
# generalized force on surge, pitch and yaw with the REMUS limits, the vehicle files' default).
name: real_actuators_spiral
description: >-
  Seed-003 spiral (eq. 34) scaled x1.5 to REMUS speed (1.5 m/s), REMUS 100 from rest: the seed-003
  virtual-velocity + adaptive NTSMC controller with tanh and with sign().
vehicle: remus100_fins
reference:
  attitude: from_velocity
  trajectory:
    type: helix
    radius: 150.0
    omega: -0.01
    phase: 1.5707963267948966
    vertical_rate: 0.15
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
  duration: 150.0
initial_state:
  position: [0.0, 142.5, 15.0]
seed: 3
metrics:
  t_from: 50.0
  settling_band: 0.5
