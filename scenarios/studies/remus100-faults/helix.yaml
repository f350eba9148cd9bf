# Study remus100-faults (docs/studies/remus100-faults.md): the fault-free case. The study runs it
# as it is and once per fault of its case list, each given with --set faults=[...] (the page lists
# the command line of every case). REMUS 100 with its propeller and fins (remus100_fins: Fossen's
# full hull, cross layout) follows the descending helix of scenarios/remus100_helix_underactuated.yaml
# (radius 30 m, 1.5 m/s) in a 0.2 m/s current with the torpedo autopilot, the seed-003 NTSMC and
# the seed-004 saturated adaptive backstepping, their settings as in that scenario.
name: remus100_faults_helix
description: >-
  REMUS 100 with propeller and fins on a descending helix (radius 30 m, 1.5 m/s) in a 0.2 m/s
  current: torpedo autopilot (LOS) vs seed-003 NTSMC vs seed-004 adaptive backstepping; faults
  start at t = 150 s.
vehicle: remus100_fins
environment:
  current: {type: constant, velocity: [0.0, 0.2, 0.0]}
reference:
  attitude: from_velocity
  trajectory:
    type: helix
    centre: [0.0, 30.0, 5.0]
    radius: 30.0
    omega: 0.05
    phase: -1.5707963267948966
    vertical_rate: 0.05
controllers:
  - name: autopilot_los
    type: torpedo_autopilot
    along_track_gain: 0.05
    lookahead: 15.0
    ki_z: 0.0
  - name: ntsmc
    type: ntsmc_backstepping
    epsilon: [1.2, 5.0, 5.0]
    nominal_overrides:
      rigid_body:
        mass_matrix:
          - [31.029, 0, 0, 0, 0, 0]
          - [0, 31.029, 0, 0, 0, 0]
          - [0, 0, 31.029, 0, 0, 0]
          - [0, 0, 0, 0.12443, 0, 0]
          - [0, 0, 0, 0, 4.0402, 0]
          - [0, 0, 0, 0, 0, 4.0278]
  - name: backstepping
    type: saturated_adaptive_backstepping
    initial_fraction: 0.3
    nominal_overrides:
      rigid_body:
        mass_matrix:
          - [31.029, 0, 0, 0, 0, 0]
          - [0, 31.029, 0, 0, 0, 0]
          - [0, 0, 31.029, 0, 0, 0]
          - [0, 0, 0, 0.12443, 0, 0]
          - [0, 0, 0, 0, 4.0402, 0]
          - [0, 0, 0, 0, 0, 4.0278]
simulation:
  dt: 0.01
  control_period: 0.02
  duration: 300.0
initial_state:
  position: [0.0, 0.0, 0.0]
  velocity: [1.5, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 100.0
  settling_band: 1.0
