# remus100-real-actuators (docs/studies/remus100-real-actuators.md), case `virtual_vehicle`: the
# seed-004 reference of Rezazadegan, Shojaei (2013), the virtual vehicle of eq. (3) under the
# Sec. V inputs (scenarios/studies/adaptive-backstepping/helix.yaml: a straight line for 150 s,
# then a climbing turn), scaled to REMUS speed: every position multiplied by sigma = 0.3 about the
# paper's origin with the time axis kept (the paper's 5 m/s becomes 1.5 m/s; angles and angular
# rates stay the paper's). The virtual vehicle keeps seed4_auv's model; its surge input is scaled
# by sigma (127.5 N -> 38.25 N = 1.5 d11) and so is its initial speed, which makes the scaled
# reference exactly sigma times the paper's (the schedule cancels every term that couples the
# channels; docs/studies/remus100-real-actuators.md §2). Initial reference state: the reading
# `psi_d0_30deg` of docs/studies/adaptive-backstepping.md (psi_d(0) = 30 deg, u_d(0) = 5 m/s ->
# 1.5 m/s), because the default reading's u_d(0) = 30 m/s would scale to 9 m/s, beyond any REMUS.
# eta_d(0) = (0, 0, -20) * 0.3, vehicle start (-50, 80, 0) * 0.3 at rest. Controller settings: the
# project's REMUS tuning of scenarios/remus100_helix_underactuated.yaml (estimates from 30 %,
# diagonal design model).
#
# This file is the `remus100_fins` arm; the study derives the others with `--set vehicle=...`.
name: real_actuators_virtual_vehicle
description: >-
  Seed-004 virtual-vehicle reference (line, then climbing turn) scaled x0.3 to REMUS speed
  (1.5 m/s), REMUS 100 from rest: the seed-004 adaptive backstepping controller.
vehicle: remus100_fins
reference:
  attitude: trajectory
  trajectory:
    type: virtual_vehicle
    model: {vehicle: seed4_auv, restoring: 69.42}
    position: [0.0, 0.0, -6.0]
    theta: 0.0
    psi: 0.52359877559829882
    velocity: [1.5, 0.0, 0.0, 0.0, 0.0]
    duration: 600.0
    dt: 0.01
    segments:
      - start: 0.0                     # straight line
        surge: {cancel_coriolis: true, constant: 38.25}   # 0.3 x (-(m22 v r - m33 w q) + 5 d11)
        pitch: {cancel_coriolis: true, cancel_damping: true, cancel_restoring: true,
                hold: {target: 0.2, kp: 1.0, kd: 1.0}}
        yaw: {cancel_coriolis: true}
      - start: 150.0                   # climbing turn
        surge: {cancel_coriolis: true, constant: 38.25}
        pitch: {cancel_coriolis: true, cancel_damping: true, cancel_restoring: true,
                hold: {target: 0.2, kp: 1.0, kd: 1.0}}
        yaw:
          cancel_coriolis: true
          sinusoids:
            - {amplitude: 5.0, omega: 0.003}
            - {amplitude: -0.5, omega: 0.005}
controllers:
  - name: backstepping
    type: saturated_adaptive_backstepping
    initial_fraction: 0.3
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
  duration: 600.0
initial_state:
  position: [-15.0, 24.0, 0.0]
seed: 4
metrics:
  t_from: 300.0
  settling_band: 0.5
