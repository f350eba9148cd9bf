# A survey a REMUS user would plan: Fossen's REMUS 100 hull (generalized force on surge, pitch and
# yaw) flies a three-leg lawnmower at 10 m depth in a 0.3 m/s cross current, steered by adaptive
# line-of-sight guidance (docs/guidance.md) whose heading and speed commands the torpedo
# autopilot tracks (heading_reference: reference_yaw). The path metrics (docs/metrics.md,
# "Path-following metrics") are reported beside the standard ones. Two autopilot tunings track
# the one ALOS reference; `--set reference.guidance.law=ilos` (or `los`) flies the same survey
# with integral (or plain) LOS.
name: remus100_survey_alos
description: >-
  REMUS 100 (Fossen hull) flies a 3-leg lawnmower survey (legs 150 m long, 30 m apart, 10 m deep)
  in a constant 0.3 m/s current from the east, with 2-D ALOS guidance (lookahead 15 m, circle of
  acceptance 10 m) and the torpedo autopilot tracking the guidance heading and speed.
vehicle: remus100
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
  duration: 400.0
initial_state:
  position: [0.0, 0.0, 10.0]
  velocity: [1.5, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 0.0
  settling_band: 1.0
