# Seed 002 (issue 10): the inner/outer-loop controllers of Tabatabaee-Nasab and Moosavian,
# "Tracking Control of Underwater Vehicles Based on Adaptive Nonlinear Robust Inner/Outer Loop
# Approach", AUT J. Mech. Eng. 8(1) (2024) 53-66, doi:10.22060/ajme.2024.22757.6072: the outer
# position PID (eq. 16) with the FLC (18), SMC (24) and adaptive integral terminal SMC (30)
# inner loops side by side. The paper assumes generalized forces in x, y, z (its Fig. 7): the
# REMUS 100 hull gets a generalized-force actuation on surge, sway and heave (the attitude is
# not controlled). The paper prints no gains: all gains are the library's placeholder defaults
# (docs/controllers/inner_outer.md section 6). The plant is perturbed +-10 % against the
# controllers' nominal model (eqs. 2-7), and the disturbance of eq. (40) acts for 35 s <= t < 55 s.
name: remus100_inner_outer
description: >-
  REMUS 100 (Fossen hull, forces in x, y, z) follows a descending helix (radius 10 m, 0.3 m/s)
  from an offset start, plant perturbed +-10 %, with the seed-002 disturbance pulse: outer PID +
  FLC vs SMC vs adaptive integral terminal SMC.
vehicle: remus100
actuation:
  type: generalized_force
  dofs: [surge, sway, heave]
  limits: {surge: 41.2, sway: 41.2, heave: 41.2}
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
  duration: 150.0
initial_state:
  position: [3.0, -3.0, 2.0]
  velocity: [0.3, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 60.0
  settling_band: 0.2
