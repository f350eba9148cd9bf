# Seed 001 (Hong et al. 2024) robustness test, Sec. 4.2: mission (57) under the current and wave
# disturbances D1 and D2 of (56) read as forces. Case robustness of `uvtrack reproduce state-transform-mpc`.
name: stmpc_robustness
description: seed-001 robustness test (57) with D1 + D2 read as generalized forces; three controllers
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
  # (56), read as generalized forces added to (8) (N, N m; the printed unit "m/s" is not that of
  # (8)): D1 = (0.5, 0.3, 0.5, 0.2, 0), D2 = (1.5 cos t, 0.5 cos 2t, cos t, 1.3 cos t, 0.2 cos t)
  # on (u, v, w, q, r), applied together. cos(w t) = sin(w t + pi/2).
  disturbances:
    - {dof: surge, constant: 0.5, amplitude: 1.5, omega: 1, phase: 1.5707963267948966}
    - {dof: sway, constant: 0.3, amplitude: 0.5, omega: 2, phase: 1.5707963267948966}
    - {dof: heave, constant: 0.5, amplitude: 1.0, omega: 1, phase: 1.5707963267948966}
    - {dof: pitch, constant: 0.2, amplitude: 1.3, omega: 1, phase: 1.5707963267948966}
    - {dof: yaw, amplitude: 0.2, omega: 1, phase: 1.5707963267948966}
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
# The paper gives no duration or control period: two periods of the sinusoid; the velocity loop at
# 100 Hz (the MPC at T = 0.1 s); the plant at 200 Hz so that the observer check can resolve the
# period means of the model force (docs/studies/state-transform-mpc.md §3).
simulation: {dt: 0.005, control_period: 0.01, log_period: 0.005, duration: 50}
