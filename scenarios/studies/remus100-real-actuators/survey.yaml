# remus100-real-actuators (docs/studies/remus100-real-actuators.md), case `survey`: the project's
# REMUS survey, scenarios/remus100_survey_alos.yaml (docs/guidance.md): a three-leg lawnmower
# (legs 150 m long, 30 m apart, 10 m deep) in a 0.3 m/s cross current, 2-D ALOS guidance, the
# torpedo autopilot tracking the guidance heading and speed in two tunings. Unchanged except the
# vehicle (this file: remus100_fins) and a 0.1 s log period. The path metrics (cross-track error
# against the active leg) are added to the standard ones. The study derives the other arms with
# `--set vehicle=remus100_full` and `--set vehicle=remus100`.
name: real_actuators_survey
description: >-
  REMUS 100 flies a 3-leg lawnmower survey (legs 150 m long, 30 m apart, 10 m deep)
  in a constant 0.3 m/s current from the east, with 2-D ALOS guidance (lookahead 15 m, circle of
  acceptance 10 m) and the torpedo autopilot tracking the guidance heading and speed.
vehicle: remus100_fins
environment:
  current: {type: constant, velocity: [0.0, -0.3, 0.0]}
reference:
  guidance:
    law: alos
    survey:
      origin: [0.0, 0.0, 10.0]
      leg_length: 150.0
      leg_spacing: 30.0
      legs: 3
      heading: 0.0
    switching: circle
    acceptance_radius: 10.0
    speed: 1.5
    lookahead: 15.0
    gamma_h: 0.004
    crab_limit: 0.5
controllers:
  - name: autopilot
    type: torpedo_autopilot
    heading_reference: reference_yaw
    yaw_rate_feedforward: false
    ki_z: 0.0
  - name: autopilot_stiff_heading
    type: torpedo_autopilot
    heading_reference: reference_yaw
    yaw_rate_feedforward: false
    kp_psi: 9.54
    kd_psi: 12.0
    ki_z: 0.0
simulation:
  dt: 0.02
  control_period: 0.02
  log_period: 0.1
  duration: 400.0
initial_state:
  position: [0.0, 0.0, 10.0]
  velocity: [1.5, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 0.0
  settling_band: 1.0
