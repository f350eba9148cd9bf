# remus100-real-actuators (docs/studies/remus100-real-actuators.md), case `inner_outer_helix`: the
# project's REMUS scenario of the seed-002 controllers (Tabatabaee-Nasab, Moosavian 2024),
# scenarios/remus100_inner_outer.yaml: outer PID + FLC vs SMC vs adaptive integral terminal SMC on a
# descending helix (radius 10 m, 0.3 m/s) from an offset start, plant perturbed +-10 %, with the
# disturbance pulse of eq. (40). Unchanged except the vehicle and the actuation, and a 0.1 s log
# period. The paper assumes forces in x, y and z (its Fig. 7); its laws command no moment.
#
# This file is the `remus100_fins` arm: only the surge force reaches the vehicle (through the
# propeller); the sway and heave forces become allocation residual, and no fin is ever commanded.
# The study derives the other arms with overrides:
#   remus100, remus100_full: --set vehicle=<it>
#       --set 'actuation={type: generalized_force, dofs: [surge, sway, heave], limits: {surge: 41.2, sway: 41.2, heave: 41.2}}'
#     (the paper's actuation; remus100 with it is scenarios/remus100_inner_outer.yaml itself)
#   remus100_full_spy: --set vehicle=remus100_full (generalized force on surge, pitch and yaw)
name: real_actuators_inner_outer_helix
description: >-
  REMUS 100 follows a descending helix (radius 10 m, 0.3 m/s) from an offset start, plant
  perturbed +-10 %, with the seed-002 disturbance pulse: outer PID + FLC vs SMC vs adaptive
  integral terminal SMC.
vehicle: remus100_fins
perturbation:
  fraction: 0.1
  parameters: [added_mass, damping.linear, damping.quadratic]
environment:
  # Eq. (40), d = 3 [sin(t/15) cos(t/5); 0; sin(t/15) sin(t/5)] (u_s(t - 35) - u_s(t - 55)) N,
  # the products written as sums of sinusoids; read as body-frame forces in surge and heave
  # (the printed fourth row cos(t/15) of a three-axis force is not used).
  disturbances:
    - {dof: surge, amplitude: 1.5, omega: 0.26666666666666666, t_start: 35.0, t_end: 55.0}
    - {dof: surge, amplitude: 1.5, omega: 0.13333333333333333, phase: 3.141592653589793, t_start: 35.0, t_end: 55.0}
    - {dof: heave, amplitude: 1.5, omega: 0.13333333333333333, phase: 1.5707963267948966, t_start: 35.0, t_end: 55.0}
    - {dof: heave, amplitude: 1.5, omega: 0.26666666666666666, phase: -1.5707963267948966, t_start: 35.0, t_end: 55.0}
reference:
  attitude: from_velocity
  trajectory:
    type: helix
    centre: [0.0, 10.0, 5.0]
    radius: 10.0
    omega: 0.03
    phase: -1.5707963267948966
    vertical_rate: 0.03
controllers:
  - name: flc
    type: io_flc
  # SMC and ATSMC with the sat boundary layer (phi = 0.05 m/s): with the literal sgn at this
  # 50 Hz controller rate both chatter (ATSMC bang-bang at the 41.2 N limits; its switching gain
  # adapts upward on the chattering |S|), see docs/controllers/inner_outer.md section 8.
  - name: smc
    type: io_smc
    switching: sat
  - name: atsmc
    type: io_atsmc
    switching: sat
simulation:
  dt: 0.01
  control_period: 0.02
  log_period: 0.1
  duration: 150.0
initial_state:
  position: [3.0, -3.0, 2.0]
  velocity: [0.3, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 60.0
  settling_band: 0.2
