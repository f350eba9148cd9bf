# remus100-manoeuvres: vertical zig-zag with the stern planes, full planes / 10 deg pitch switch,
# full propulsion, execute at t = 40 s, starting at 30 m depth.
name: remus100_manoeuvre_vertical_zigzag
description: "REMUS 100 manoeuvring test: vertical zig-zag, full stern planes, 10 deg pitch switch"
vehicle: remus100
reference:
  trajectory: {type: straight_line, start: [0, 0, 30], velocity: [2.5, 0, 0]}
controllers:
  - name: zigzag
    type: zigzag
    dof: pitch
    command: 1000.0
    switch_angle: 0.17453292519943295
    t_start: 40.0
    surge_force: 1000.0
simulation:
  dt: 0.01
  control_period: 0.02
  duration: 120.0
initial_state:
  position: [0.0, 0.0, 30.0]
  velocity: [2.4, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 40.0
