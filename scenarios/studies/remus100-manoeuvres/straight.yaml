# remus100-manoeuvres (docs/studies/remus100-manoeuvres.md): full propulsion from rest, fins at
# zero; the steady speed and the approach speed of the other cases. A surge command beyond the
# actuation's limit is full propulsion (generalized force clipped at 41.20 N; fin-and-propeller
# allocation at n_max = 1525 rpm). The vehicle is set by the study (--set vehicle=...).
name: remus100_manoeuvre_straight
description: "REMUS 100 manoeuvring test: full propulsion from rest, steady speed"
vehicle: remus100
reference:
  trajectory: {type: straight_line, start: [0, 0, 10], velocity: [2.5, 0, 0]}
controllers:
  - name: open_loop
    type: open_loop
    terms:
      - {dof: surge, value: 1000.0}
simulation:
  dt: 0.01
  control_period: 0.02
  duration: 150.0
initial_state:
  position: [0.0, 0.0, 10.0]
  velocity: [0, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 100.0
