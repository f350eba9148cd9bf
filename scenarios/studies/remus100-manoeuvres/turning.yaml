# remus100-manoeuvres: turning circle at full rudder to starboard (a yaw-moment command beyond the
# actuation's limit) from a straight approach at full propulsion; execute at t = 40 s.
name: remus100_manoeuvre_turning
description: "REMUS 100 manoeuvring test: turning circle, full rudder to starboard at t = 40 s"
vehicle: remus100
reference:
  trajectory: {type: straight_line, start: [0, 0, 10], velocity: [2.5, 0, 0]}
controllers:
  - name: open_loop
    type: open_loop
    terms:
      - {dof: surge, value: 1000.0}
      - {dof: yaw, value: 1000.0, t_start: 40.0}
simulation:
  dt: 0.01
  control_period: 0.02
  duration: 160.0
initial_state:
  position: [0.0, 0.0, 10.0]
  velocity: [2.4, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 40.0
