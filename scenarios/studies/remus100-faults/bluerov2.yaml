# Study remus100-faults (docs/studies/remus100-faults.md): the thruster-vehicle cases. The
# BlueROV2 Heavy helix of scenarios/default.yaml (8 thrusters with first-order dynamics, PID vs
# computed torque, 0.2 m/s current, plant perturbed +-10 %, seed 7); the study adds one thruster
# failure at t = 100 s with --set faults=[...].
name: remus100_faults_bluerov2
description: >-
  BlueROV2 Heavy on the default helix (radius 4 m) in a 0.2 m/s current, PID vs computed torque;
  a thruster fails at t = 100 s.
vehicle: bluerov2_heavy
perturbation:
  fraction: 0.1
  parameters: [added_mass, damping.linear, damping.quadratic]
environment:
  current: {type: constant, velocity: [0.14, 0.14, 0.0]}
reference:
  attitude: heading_from_velocity
  trajectory:
    type: helix
    centre: [0.0, 0.0, 2.0]
    radius: 4.0
    omega: 0.05
    phase: 0.0
    vertical_rate: 0.02
controllers:
  - name: pid
    type: pid
    kp: [60, 60, 60, 20, 20, 20]
    ki: [6, 6, 6, 2, 2, 2]
    kd: [80, 80, 80, 8, 8, 8]
    integral_limit: [20, 20, 20, 5, 5, 5]
    restoring_compensation: true
  - name: computed_torque
    type: computed_torque
    kp: [4.0, 4.0, 4.0, 25.0, 25.0, 25.0]
    kd: [4.0, 4.0, 4.0, 10.0, 10.0, 10.0]
simulation:
  dt: 0.01
  control_period: 0.02
  duration: 200.0
initial_state:
  position: [4.0, -1.0, 0.0]
  attitude: [0.0, 0.0, 1.2]
seed: 7
metrics:
  t_from: 60.0
  settling_band: 0.1
