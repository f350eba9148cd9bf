# Seed 001 underwater research task, Sec. 4.4, diving experiment R1 of (59): a straight line. Case line.
name: stmpc_line
description: seed-001 diving experiment, line R1 of (59); three controllers, the proposed one in its diving stage
vehicle: remus100_prestero
# Assumption 2 of the paper: buoyancy equals weight and the centre of gravity is at the centre of
# buoyancy (the body origin): no restoring forces. Roll is locked (phi = 0; the paper models roll
# as self-righting and leaves it out of both models).
vehicle_overrides:
  rigid_body: {r_g: [0, 0, 0]}
  restoring: {weight: 306, buoyancy: 306}
locked_dofs: [roll]
# The paper's sliding-mode law (36) commands a generalized force on all five DOFs; a real
# cross-rudder REMUS has no direct sway or heave force (docs/controllers/sliding_mode_velocity.md §3).
actuation: {type: generalized_force, dofs: [surge, sway, heave, pitch, yaw]}
# eta(0) = (0.5, 0, 0, 0, 0), v(0) = 0 (Sec. 4.1).
initial_state: {position: [0.5, 0, 0]}
reference:
  attitude: from_velocity
  # (59) R1 read as (4 t, 0, t), NED depth t (the minus signs of (59) are lost; a diving test descends).
  trajectory: {type: straight_line, start: [0, 0, 0], velocity: [4, 0, 1]}
# The diving experiments are the diving stage alone: the proposed controller keeps its 3-DOF MPC
# and SMC throughout (a target depth below the run's reach).
# The three controllers of Sec. 4.1, identical conditions: the proposed state-transform MPC + SMC
# with the prescribed-time observer (eq. 37, Tables 1-3 values), "MPC-SMC" (5-DOF MPC and 5-DOF
# SMC with the same observer throughout) and "MPC" (the 5-DOF MPC followed by the velocity loop's
# linear term only: c = k2 = 0, no observer; docs/controllers/state_transform_mpc.md §8).
controllers:
  - name: proposed
    type: state_transform_mpc
    target_depth: 1000
    velocity: {disturbance_observer: {type: ptdo}}
  - name: mpc_smc
    type: state_transform_mpc
    transform: false
    velocity: {disturbance_observer: {type: ptdo}}
  - name: mpc
    type: state_transform_mpc
    transform: false
    velocity: {c: [0, 0, 0, 0, 0, 0], k2: [0, 0, 0, 0, 0, 0]}
simulation: {dt: 0.01, control_period: 0.01, duration: 30}
