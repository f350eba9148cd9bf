# remus100-manoeuvres: horizontal zig-zag, full rudder / 20 deg heading switch (the REMUS rudder
# is limited to 15 deg, so the 20/20 test of ship practice cannot be run), full propulsion,
# execute at t = 40 s. The study also runs it with a 10 deg switch (--set).
name: remus100_manoeuvre_zigzag
description: "REMUS 100 manoeuvring test: horizontal zig-zag, full rudder, 20 deg switch"
vehicle: remus100
reference:
  trajectory: {type: straight_line, start: [0, 0, 10], velocity: [2.5, 0, 0]}
controllers:
  - name: zigzag
    type: zigzag
    dof: yaw
    command: 1000.0
    switch_angle: 0.3490658503988659
    t_start: 40.0
    surge_force: 1000.0
simulation:
  dt: 0.01
  control_period: 0.02
  duration: 140.0
initial_state:
  position: [0.0, 0.0, 10.0]
  velocity: [2.4, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 40.0
