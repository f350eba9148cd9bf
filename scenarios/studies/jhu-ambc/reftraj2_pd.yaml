# Seed 000 Sec. III-B / III-D, Fig. 5: the cross-validation recording. A PD controller drives the
# JHU ROV along RefTraj2 (Table I) in x, y, z and heading while roll and pitch are excited open
# loop by the torques of Table I (35 N m at 0.55 rad/s, 30 N m at 0.65 rad/s, as cosines) and
# left to the buoyancy moment; 10 minutes recorded. Implementation: the core body-frame `pid`
# (kp = 300, kd = 100 as the paper's PDC) on a generalized-force actuation of surge, sway, heave
# and yaw only (roll and pitch unactuated, so the controller applies nothing there), with the
# open-loop torques as environment disturbances (log columns tau_d.K, tau_d.M). The replay drives
# its model with the applied force tau + tau_d, so the thruster model does not matter for the
# recording; logged at the control period (the replay holds each sample). Part of
# `uvtrack reproduce jhu-ambc`.
name: jhu_reftraj2_pd
description: >-
  JHU ROV, PD on x, y, z, heading of RefTraj2 with open-loop roll/pitch torques (Table I), 10 minutes.
vehicle: jhu_rov
actuation: {type: generalized_force, dofs: [surge, sway, heave, yaw]}
sensors: {enabled: true}
environment:
  disturbances:
    - {dof: roll, amplitude: 35.0, omega: 0.55, phase: 1.5707963267948966}
    - {dof: pitch, amplitude: 30.0, omega: 0.65, phase: 1.5707963267948966}
reference:
  attitude: trajectory
  trajectory:
    type: sum_of_sinusoids
    x: {terms: [{amplitude: 0.50, omega: 0.185, phase: 1.5707963267948966}]}
    y: {terms: [{amplitude: 0.50, omega: 0.286, phase: 1.5707963267948966}]}
    z: {offset: 2.0, terms: [{amplitude: 0.30, omega: 0.242, phase: 1.5707963267948966}]}
    phi: {terms: []}
    theta: {terms: []}
    psi: {terms: [{amplitude: 2.356194490192345, omega: 0.0824, phase: 1.5707963267948966}]}
controllers:
  - name: pd
    type: pid
    kp: [300, 300, 300, 0, 0, 300]
    kd: [100, 100, 100, 0, 0, 100]
simulation:
  dt: 0.01
  control_period: 0.01
  duration: 600.0
  log_period: 0.01
initial_state:
  position: [0.5, 0.5, 2.3]
  attitude: [0.0, 0.0, 2.356194490192345]
seed: 0
