# remus100-manoeuvres (docs/studies/remus100-manoeuvres.md): depth step 10 -> 20 m at t = 20 s at 1.5 m/s with the
# torpedo autopilot following the set points through Fossen's third-order reference model
# (setpoint_filter, docs/guidance.md §2; depth w_n = 0.2 rad/s, heading w_n = 0.15 rad/s, zeta = 1).
# The study also runs it unfiltered (--set reference.trajectory.depth.omega=20: the set point
# reaches the autopilot within about 0.3 s, "stepping straight in"). The vehicle is set by the
# study (--set vehicle=...).
name: remus100_manoeuvre_depth_step
description: "REMUS 100 manoeuvring test: depth step 10 -> 20 m at t = 20 s, torpedo autopilot"
vehicle: remus100
reference:
  trajectory:
    type: setpoint_filter
    setpoints:
      - {time: 0.0, depth: 10.0, heading: 0.0, speed: 1.5}
      - {time: 20.0, depth: 20.0}
    depth: {omega: 0.2, zeta: 1.0}
    heading: {omega: 0.15, zeta: 1.0}
    speed: {omega: 0.5, zeta: 1.0}
    duration: 150.0
controllers:
  - name: autopilot
    type: torpedo_autopilot
    heading_reference: reference_yaw
simulation:
  dt: 0.01
  control_period: 0.02
  duration: 150.0
initial_state:
  position: [0.0, 0.0, 10.0]
  velocity: [1.5, 0, 0, 0, 0, 0]
seed: 1
metrics:
  t_from: 20.0
