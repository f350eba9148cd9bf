# remus100-real-actuators (docs/studies/remus100-real-actuators.md), case `stmpc_line`: the
# project's REMUS scenario of the seed-001 controllers (Hong et al. 2024),
# scenarios/remus100_state_transform_mpc.yaml: a 1.5 m/s line descending at 0.1 m/s from the
# paper's initial pose eta(0) = (0.5, 0, 0, 0, 0), nu(0) = 0, roll locked (the paper's Assumption 2),
# the proposed state-transform MPC-SMC, "MPC-SMC" and "MPC". Unchanged except the vehicle (there:
# remus100_prestero; here the three models of one hull) and the actuation, and a 0.1 s log period.
#
# This file is the `remus100_fins` arm: the propeller and the cross-layout fins command surge,
# pitch and yaw through the allocation; the sway and heave forces the paper's sliding-mode law
# commands become allocation residual. The study derives the other arms with overrides:
#   remus100, remus100_full: --set vehicle=<it>
#       --set 'actuation={type: generalized_force, dofs: [surge, sway, heave, pitch, yaw]}'
#     (the paper's actuation, as in scenarios/remus100_state_transform_mpc.yaml: no limits)
#   remus100_full_spy: --set vehicle=remus100_full (its default: generalized force on surge,
#     pitch and yaw with the REMUS limits, the DOFs the fins command)
name: real_actuators_stmpc_line
description: >-
  Seed-001 controllers on a descending 1.5 m/s line from the paper's initial pose: state-transform
  MPC-SMC vs MPC-SMC vs MPC, REMUS 100.
vehicle: remus100_fins
locked_dofs: [roll]
reference:
  attitude: from_velocity
  trajectory: {type: straight_line, start: [0, 0, 0], velocity: [1.5, 0, 0.1]}
initial_state: {position: [0.5, 0, 0]}
controllers:
  - {name: proposed, type: state_transform_mpc, target_depth: 5}
  - {name: mpc_smc, type: state_transform_mpc, transform: false}
  - name: mpc
    type: state_transform_mpc
    transform: false
    velocity: {c: [0, 0, 0, 0, 0, 0], k2: [0, 0, 0, 0, 0, 0]}
simulation: {dt: 0.01, control_period: 0.02, log_period: 0.1, duration: 100}
metrics: {t_from: 20}
