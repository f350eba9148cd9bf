# The seed-001 controller family on the Prestero REMUS (docs/controllers/state_transform_mpc.md):
# a 1.5 m/s line descending at 0.1 m/s from the paper's initial pose eta(0) = (0.5, 0, 0, 0, 0),
# nu(0) = 0. Roll is locked (the paper's Assumption 2) and the actuation is a generalized force on
# u, v, w, q, r, as the paper's sliding-mode law assumes; a real cross-rudder REMUS has no direct
# sway or heave force (docs/controllers/sliding_mode_velocity.md §3). The three controllers of the
# paper's comparisons: the proposed state-transform MPC-SMC (3-DOF MPC and SMC until 0.9 x 5 m,
# 5-DOF after), "MPC-SMC" (5-DOF throughout) and "MPC" (the 5-DOF MPC with the velocity loop
# reduced to its linear term, c = k2 = 0). Not the paper's missions (57)-(60): those are the
# reproduction study's.
name: remus100_state_transform_mpc
description: state-transform MPC-SMC vs MPC-SMC vs MPC on a descending line (REMUS, Prestero coefficients)
vehicle: remus100_prestero
locked_dofs: [roll]
actuation: {type: generalized_force, dofs: [surge, sway, heave, pitch, yaw]}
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
simulation: {dt: 0.01, control_period: 0.02, duration: 100}
metrics: {t_from: 20}
