# Seed 001 robustness test, Sec. 4.2, second reading of (56): D1, D2 as accelerations (forces = M_ii x value).
name: stmpc_robustness_acceleration_reading
description: seed-001 robustness test (57) with D1 + D2 read as accelerations; three controllers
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
environment:
  # (56), second reading: the printed values are accelerations (m/s^2, rad/s^2), i.e. d/M of (8),
  # so the force is the diagonal inertia m - X_udot, ... of (8) times the value. With the vehicle
  # file (mass 30.48 kg, I_yy = I_zz = 3.45 kg m^2, X_udot = -0.93, Y_vdot = Z_wdot = -35.5,
  # M_qdot = N_rdot = -4.88): M_uu = 31.41, M_vv = M_ww = 65.98 kg, M_qq = M_rr = 8.33 kg m^2.
  # D1 = (15.705, 19.794, 32.99, 1.666, 0), D2 amplitudes (47.115, 32.99, 65.98, 10.829, 1.666).
  disturbances:
    - {dof: surge, constant: 15.705, amplitude: 47.115, omega: 1, phase: 1.5707963267948966}
    - {dof: sway, constant: 19.794, amplitude: 32.99, omega: 2, phase: 1.5707963267948966}
    - {dof: heave, constant: 32.99, amplitude: 65.98, omega: 1, phase: 1.5707963267948966}
    - {dof: pitch, constant: 1.666, amplitude: 10.829, omega: 1, phase: 1.5707963267948966}
    - {dof: yaw, amplitude: 1.666, omega: 1, phase: 1.5707963267948966}
reference:
  attitude: from_velocity
  # (57) read as x = 4 sin(0.25 t), y = 0.25 t, z_up = -(4 sin(0.25 t) + 13), i.e. NED depth
  # 13 + 4 sin(0.25 t) (docs/studies/state-transform-mpc.md §2). sin(a) = cos(a - pi/2).
  trajectory:
    type: cosine_path
    offset: [0, 0, 13]
    velocity: [0, 0.25, 0]
    amplitude: [4, 0, 4]
    omega: 0.25
    phase: -1.5707963267948966
# The three controllers of Sec. 4.1, identical conditions: the proposed state-transform MPC + SMC
# with the prescribed-time observer (eq. 37, Tables 1-3 values), "MPC-SMC" (5-DOF MPC and 5-DOF
# SMC with the same observer throughout) and "MPC" (the 5-DOF MPC followed by the velocity loop's
# linear term only: c = k2 = 0, no observer; docs/controllers/state_transform_mpc.md §8).
controllers:
  - name: proposed
    type: state_transform_mpc
    target_depth: 13
    velocity: {disturbance_observer: {type: ptdo}}
  - name: mpc_smc
    type: state_transform_mpc
    transform: false
    velocity: {disturbance_observer: {type: ptdo}}
  - name: mpc
    type: state_transform_mpc
    transform: false
    velocity: {c: [0, 0, 0, 0, 0, 0], k2: [0, 0, 0, 0, 0, 0]}
simulation: {dt: 0.005, control_period: 0.01, duration: 50}
