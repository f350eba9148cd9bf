# A REMUS 100 (Fossen hull, generalized force on surge, pitch and yaw) holds a straight line at
# 3 m depth in a moderate irregular sea (docs/environment.md §3.3): JONSWAP, H_s = 1.5 m,
# T_p = 7 s, the waves coming from the north (travelling towards south, direction = pi) while the
# vehicle heads north-east: bow-quartering seas 45° on its port bow, which load surge, sway, heave,
# pitch and yaw. The hull is the 1.6 m x 0.19 m spheroid of PVS remus100.py. Compare the run at
# 3 m with a deeper one:
#   uvtrack compare scenarios/remus100_waves.yaml --set reference.trajectory.start=[0,0,10] \
#     --set initial_state.position=[0,0,10]
name: remus100_waves
description: >-
  REMUS 100 (Fossen hull) on a straight line at 3 m depth, 1.5 m/s, in H_s = 1.5 m, T_p = 7 s
  JONSWAP seas 45° on its port bow; the torpedo autopilot with line-of-sight vs reference heading.
vehicle: remus100
environment:
  disturbances:
    - type: waves
      significant_height: 1.5
      peak_period: 7.0
      direction: 3.141592653589793
      length: 1.6
      diameter: 0.19
reference:
  attitude: from_velocity
  trajectory: {type: straight_line, start: [0, 0, 3], velocity: [1.0606601717798212, 1.0606601717798212, 0]}
controllers:
  - name: autopilot_los
    type: torpedo_autopilot
    along_track_gain: 0.05
    lookahead: 15.0
    ki_z: 0.0
  - name: autopilot_yaw
    type: torpedo_autopilot
    heading_reference: reference_yaw
    along_track_gain: 0.05
    ki_z: 0.0
simulation:
  dt: 0.01
  control_period: 0.02
  duration: 300.0
initial_state:
  position: [0.0, 0.0, 3.0]
  attitude: [0.0, 0.0, 0.7853981633974483]
  velocity: [1.5, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 60.0
  settling_band: 0.5
