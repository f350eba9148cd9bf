# Disturbance-observer-based compensation (docs/observers.md §4): the conditions of
# scenarios/default.yaml (BlueROV2 Heavy, 8 thrusters, helix, 0.2 m/s current, hydrodynamics
# perturbed +-10 % against the nominal model) with constant and sinusoidal disturbance forces
# added; computed torque without and with the nonlinear disturbance observer (Chen et al. 2000).
name: bluerov2_helix_ndob
description: >-
  BlueROV2 Heavy tracks the default helix in a 0.2 m/s current with 15 N surge, a 10 N sway
  sinusoid and 2 N m yaw disturbances; computed torque without and with a disturbance observer.
vehicle: bluerov2_heavy
perturbation:
  fraction: 0.1
  parameters: [added_mass, damping.linear, damping.quadratic]
environment:
  current: {type: constant, velocity: [0.14, 0.14, 0.0]}
  disturbances:
    - {dof: surge, constant: 15.0}
    - {dof: sway, amplitude: 10.0, omega: 0.2}
    - {dof: yaw, constant: 2.0}
reference:
  attitude: heading_from_velocity
  trajectory: {type: helix, centre: [0.0, 0.0, 2.0], radius: 4.0, omega: 0.05, vertical_rate: 0.02}
controllers:
  - name: computed_torque
    type: computed_torque
    kp: [4.0, 4.0, 4.0, 25.0, 25.0, 25.0]
    kd: [4.0, 4.0, 4.0, 10.0, 10.0, 10.0]
  - name: computed_torque_ndob
    type: computed_torque
    kp: [4.0, 4.0, 4.0, 25.0, 25.0, 25.0]
    kd: [4.0, 4.0, 4.0, 10.0, 10.0, 10.0]
    disturbance_observer: {type: nonlinear_disturbance_observer, gain: [2, 2, 2, 2, 2, 2]}
simulation: {dt: 0.01, control_period: 0.02, duration: 200.0}
initial_state: {position: [4.0, -1.0, 0.0], attitude: [0.0, 0.0, 1.2]}
seed: 7
metrics: {t_from: 60.0, settling_band: 0.1}
