# JHU ROV six-thruster layout (ASSUMED geometry; seed paper 000 gives none). Selected by a scenario
# with `actuation_file: jhu_rov_thrusters`; the vehicle file vehicles/jhu_rov.yaml keeps its
# generalized-force default. Derivation and alternatives: docs/vehicles/jhu_rov.md §6.
#
# As shipped the thrusters are "ideal" (applied thrust = allocated command). For the paper's
# "real" thrusters (propeller-speed lag and the 5 N reversal stiction of Fig. 3) a scenario adds
#   actuation_overrides: {dynamics: propeller_speed, reversal_threshold: 5.0}
name: jhu_rov_thrusters
description: "Assumed six-thruster layout for the JHU ROV: two aft surge thrusters (X, yaw), two vertical thrusters fore and aft (Z, pitch), two lateral thrusters above and below the origin (Y, roll); full 6-DOF authority, block-diagonal configuration matrix"
vehicle: jhu_rov
provenance:
  actuation.thrusters: "ASSUMED (seed 000 Sec. III-A only says six 1.5 kW DC thrusters give full control authority in 6 DOF; Sec. III-C names 'the two thrusters actuating vehicle pitch'). Positions chosen to fit a ~1.5 m frame: surge pair at x = -0.4 m, y = -+0.3 m; vertical pair at x = +-0.45 m; lateral pair at z = -+0.25 m. Thrust box +-250 N: assumed (no limits are published)"
  actuation.time_constant: "ASSUMED 0.1 s propeller-speed lag (used only with dynamics first_order or propeller_speed); the paper publishes no thruster transient"
  actuation.thrust_coefficient: "ASSUMED k_th = 0.011 N s^2/rad^2 (f = k w|w|, seed 000 Sec. III-A): 250 N at about 150 rad/s (1430 rpm); the paper's calibrated k_th is not published"
  actuation.reversal_threshold: "0 as shipped (ideal thrusters); the paper's observed value is 5 N (Sec. III-C / Fig. 3: the output stays zero until the command reaches 5 N after a reversal) -- set it through actuation_overrides"
actuation:
  type: thrusters
  thrusters:
    - {name: surge_port, position: [-0.4, -0.3, 0.0], direction: [1, 0, 0], min: -250, max: 250}
    - {name: surge_stbd, position: [-0.4, 0.3, 0.0], direction: [1, 0, 0], min: -250, max: 250}
    - {name: vert_fore, position: [0.45, 0.0, 0.0], direction: [0, 0, 1], min: -250, max: 250}
    - {name: vert_aft, position: [-0.45, 0.0, 0.0], direction: [0, 0, 1], min: -250, max: 250}
    - {name: lat_upper, position: [0.0, 0.0, -0.25], direction: [0, 1, 0], min: -250, max: 250}
    - {name: lat_lower, position: [0.0, 0.0, 0.25], direction: [0, 1, 0], min: -250, max: 250}
  saturation: scale
  dynamics: none
  time_constant: 0.1
  thrust_coefficient: 0.011
  reversal_threshold: 0.0
