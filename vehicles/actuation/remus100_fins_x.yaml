# REMUS 100 stern propeller with four independent fins in an X (45 deg) instead of the cruciform
# pairs: an ASSUMED layout for allocation studies (the REMUS 100 has a cruciform tail). Fin area,
# x station, deflection limit and servo lag as PVS's fins; the radial station, the lift slope and
# the rate limits are assumptions. Selected with `vehicle: remus100` and
# `actuation_file: remus100_fins_x`. docs/actuation.md §3.13.
name: remus100_fins_x
description: "REMUS 100 stern propeller (PVS values) and four independent X fins at 45 deg (assumed geometry), allocation on surge, roll, pitch and yaw"
vehicle: remus100
provenance:
  actuation.density: "PVS remus100.py (commit c717e073d7a8, 2025-05-13): rho = 1026 kg/m^3"
  actuation.propeller: "PVS remus100.py, as in remus100_fins_cross.yaml (ALLEN00 calibration: 2.5 m/s at 1525 rpm); rate_limit_rpm_per_s 1000: ASSUMED (no published motor limit)"
  actuation.fins: "ASSUMED X layout: each fin S_fin = 0.00665 m^2 (PVS), x = -0.8 m (PVS x_r, x_s), centre of pressure 0.1 m from the axis (assumed), span axis radial, lift slope 0.6 per rad (assumed: the mean of PVS's CL_delta_r = 0.5 and CL_delta_s = 0.7), max 15 deg and T_delta = 0.1 s (PVS), rate limit 1 rad/s and stall 20 deg (assumed)"
  actuation.design_speed: "2.5 m/s (ALLEN00 / PVS calibration speed)"
  actuation.allocation_floor_speed: "ASSUMED 0.5 m/s (uvtrack's zero-speed rule)"
actuation:
  type: fins_propeller
  density: 1026.0
  propeller:
    diameter: 0.14
    K_T0: 0.4566
    K_Q0: 0.0700
    K_Tmax: 0.1798
    K_Qmax: 0.0312
    J_max: 0.6632
    wake_fraction: 0.056
    thrust_deduction: 0.1
    n_max_rpm: 1525.0
    time_constant: 1.0
    rate_limit_rpm_per_s: 1000.0
    roll_torque_factor: 0.1
  fins:
    - {name: fin_lower_stbd, position: [-0.8, 0.07071067811865477, 0.07071067811865475],
       span_axis: [0, 0.7071067811865476, 0.7071067811865475], area: 0.00665, lift_slope: 0.6,
       stall_angle: 0.3490658503988659, max_angle: 0.2617993877991494, time_constant: 0.1, rate_limit: 1.0}
    - {name: fin_lower_port, position: [-0.8, -0.07071067811865475, 0.07071067811865477],
       span_axis: [0, -0.7071067811865475, 0.7071067811865476], area: 0.00665, lift_slope: 0.6,
       stall_angle: 0.3490658503988659, max_angle: 0.2617993877991494, time_constant: 0.1, rate_limit: 1.0}
    - {name: fin_upper_port, position: [-0.8, -0.07071067811865477, -0.07071067811865475],
       span_axis: [0, -0.7071067811865477, -0.7071067811865475], area: 0.00665, lift_slope: 0.6,
       stall_angle: 0.3490658503988659, max_angle: 0.2617993877991494, time_constant: 0.1, rate_limit: 1.0}
    - {name: fin_upper_stbd, position: [-0.8, 0.07071067811865474, -0.07071067811865477],
       span_axis: [0, 0.7071067811865474, -0.7071067811865477], area: 0.00665, lift_slope: 0.6,
       stall_angle: 0.3490658503988659, max_angle: 0.2617993877991494, time_constant: 0.1, rate_limit: 1.0}
  layout: x
  inflow: none
  force_directions: flow
  design_speed: 2.5
  allocation_floor_speed: 0.5
