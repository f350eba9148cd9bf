# REMUS 100 fins and propeller in the form of T. I. Fossen's Python Vehicle Simulator (PVS): the
# rudder pair and the stern-plane pair are one fin each of twice the fin area on the x axis, fin
# forces fixed in the body, effective angle = deflection. With the hull of vehicles/remus100.yaml
# it reproduces PVS's actuation force tau exactly (tests/unit/fins_propeller_test.cpp). Selected by
# a scenario with `vehicle: remus100` and `actuation_file: remus100_fins_cross`; the vehicle file
# keeps its generalized-force default. Equations and every difference to PVS: docs/actuation.md §3.13.
name: remus100_fins_cross
description: "REMUS 100 stern propeller and cruciform fins (rudder pair, stern-plane pair), PVS-equivalent form: Wageningen-fit propeller with first-order speed lag, fin lift/drag with first-order servos"
vehicle: remus100
provenance:
  actuation.density: "PVS remus100.py (commit c717e073d7a8, 2025-05-13): rho = 1026 kg/m^3"
  actuation.propeller: "PVS remus100.py: D_prop = 0.14 m, t_prop = 0.1, Va = 0.944 U (wake fraction 0.056), Wageningen B-series fit via MSS (3 blades, blade-area ratio 0.718): J_max = 0.6632, K_T0 = 0.4566, K_Q0 = 0.0700, K_Tmax = 0.1798, K_Qmax = 0.0312; n_max = 1525 rpm (ALLEN00: 2.5 m/s at 1525 rpm, B. Allen, W. S. Vorus, T. Prestero 2000, OCEANS 2000, doi:10.1109/OCEANS.2000.882209); T_n = 1.0 s; PVS divides the propeller torque by 10 on roll ('to match experimental results'): roll_torque_factor 0.1"
  actuation.fins: "PVS remus100.py: S_fin = 0.00665 m^2, A_r = A_s = 2 S_fin = 0.0133 m^2, CL_delta_r = 0.5, CL_delta_s = 0.7, x_r = x_s = -0.8 m (= -L/2), deltaMax = 15 deg, T_delta = 0.1 s; drag C_D = CL_delta delta^2 (PVS's fin drag); span axes -z (rudder) and +y (stern plane) make uvtrack's right-hand deflection equal PVS's delta_r, delta_s sign convention"
  actuation.design_speed: "2.5 m/s, the ALLEN00 / PVS calibration speed at which vehicles/remus100.yaml's generalized-force limits were derived"
  actuation.allocation_floor_speed: "ASSUMED 0.5 m/s (uvtrack's zero-speed rule, docs/actuation.md §3.13.4; not a PVS quantity)"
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
    roll_torque_factor: 0.1
  fins:
    - {name: rudder, position: [-0.8, 0.0, 0.0], span_axis: [0, 0, -1], area: 0.0133, lift_slope: 0.5,
       max_angle: 0.2617993877991494, time_constant: 0.1}
    - {name: stern_plane, position: [-0.8, 0.0, 0.0], span_axis: [0, 1, 0], area: 0.0133, lift_slope: 0.7,
       max_angle: 0.2617993877991494, time_constant: 0.1}
  layout: cross
  inflow: none
  force_directions: body
  design_speed: 2.5
  allocation_floor_speed: 0.5
