# REMUS 100 as T. I. Fossen's reference model (PythonVehicleSimulator remus100.py): the hull of
# remus100_full (exp(-3 U_r) fade, lift/drag against alpha, cross-flow strip integral) with the
# propeller and fins of vehicles/actuation/remus100_fins_cross.yaml as its default actuation, so
# any controller's generalized force goes through the fin-and-propeller allocation.
# Hull: docs/vehicles/remus100_full.md; actuation: docs/actuation.md section 3.13.
name: remus100_fins
description: "REMUS 100 as Fossen's reference model (PVS remus100.py): the full hull of remus100_full with the stern propeller and the cross-layout fins (rudder pair, stern-plane pair) driven through the fins_propeller allocation"
sources:
  PVS: "T. I. Fossen, Python Vehicle Simulator, github.com/cybergalactic/PythonVehicleSimulator: src/python_vehicle_simulator/vehicles/remus100.py and lib/gnc.py (crossFlowDrag, forceLiftDrag, Hoerner), commit c717e073d7a8 (2025-05-13)"
  F21: "T. I. Fossen (2021), Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Wiley, ISBN 978-1-119-57505-4, section 8.4.2 (spheroid rigid body and Lamb k-factors) as cited by PVS"
  ALLEN00: "B. Allen, W. S. Vorus, T. Prestero (2000), Propulsion system performance enhancements on REMUS AUVs, OCEANS 2000, doi:10.1109/OCEANS.2000.882209 (hull C_d = 0.42; 2.5 m/s at 1525 rpm), as used by PVS"
rigid_body:
  mass: 31.0294
  inertia: [0.124428, 4.04018, 4.02777]
  r_g: [0, 0, 0.02]
restoring:
  weight: 304.398
  buoyancy: 304.398
  r_b: [0, 0, 0]
added_mass: [0.838909, 29.4376, 29.4376, 0.0336048, 3.42621, 3.42621]
added_mass_coriolis: no_munk
damping:
  linear: [1.59341, 3.02335, 3.02335, 0.588519, 10.7873, 7.45398]
  hull:
    linear_fade: {dofs: [surge, sway], rate: 3}
    lift_drag: {density: 1026, span: 0.19, area: 0.2128, cd0: 0.0559596, oswald: 0.7}
    cross_flow: {density: 1026, length: 1.6, draft: 0.19, cd_2d: 1.19773, intervals: 20}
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
provenance:
  rigid_body.mass: "PVS/F21: m = 4/3 pi rho a b^2 with rho = 1026 kg/m^3, a = L/2 = 0.8 m, b = D/2 = 0.095 m -> 31.0294 kg (derived)"
  rigid_body.inertia: "PVS/F21: spheroid I_CG = diag(2/5 m b^2, 1/5 m (a^2+b^2), 1/5 m (a^2+b^2)) = diag(0.112016, 4.02777, 4.02777), moved to the CO as PVS does (H(r_g)^T M_CG H(r_g)): I_CO = I_CG + m (|r_g|^2 I - r_g r_g^T) adds m z_g^2 = 0.012412 to Ixx and Iyy (derived)"
  rigid_body.r_g: "PVS: r_bG = [0, 0, 0.02] m (CG 2 cm below the CO)"
  restoring.weight: "PVS: W = m g with g = 9.81 m/s^2 -> 304.398 N (derived)"
  restoring.buoyancy: "PVS: B = W (neutrally buoyant by construction)"
  restoring.r_b: "PVS: r_bB = [0, 0, 0] m (CO at the CB)"
  added_mass: "PVS/F21: M_A = diag(m k1, m k2, m k2, r44 I_x, k' I_y, k' I_y) with Lamb's factors for e = sqrt(1-(b/a)^2) = 0.992924: k1 = 0.0270359, k2 = 0.948702, k' = 0.850647, r44 = 0.3, I_x, I_y about the CG (derived)"
  added_mass_coriolis: "PVS: C_A = m2c(M_A, nu_r) with C_A(5,1), C_A(1,5), C_A(5,3), C_A(3,5), C_A(6,1), C_A(1,6), C_A(6,2), C_A(2,6) set to zero (no Munk moments), which is uvtrack's no_munk"
  damping.hull.linear_fade: "PVS remus100.py: D[0][0] and D[1][1] are multiplied by exp(-3 U_r) (surge and sway linear damping vanish at speed, where lift/drag and cross-flow dominate); yaw is not faded at this commit"
  damping.hull.lift_drag: "PVS forceLiftDrag(diam, S, CD_0, alpha, U_r) with coeffLiftDrag sigma = 0 (linear lift) and Oswald e = 0.7: span b = D = 0.19 m, S = 0.7 L D = 0.2128 m^2, CD_0 = Cd pi b^2 / S = 0.42 pi 0.095^2 / 0.2128 = 0.0559596 (ALLEN00 Cd = 0.42), rho = 1026 (derived)"
  damping.hull.cross_flow: "PVS crossFlowDrag(L, diam, diam, nu_r): rho = 1026, L = 1.6 m, draft T = D = 0.19 m, n = 20 strips summed over 21 points x = -L/2 ... L/2 each weighted dx = L/20; Cd_2D = Hoerner(B = T = 0.19) at B/2T = 0.5, linear interpolation of PVS's table between (0.4933, 1.2108) and (0.5585, 1.0836) = 1.19773 (derived)"
  damping.linear: "PVS low-speed linear damping D = diag(M11/T_surge, M22/T_sway, M33/T_heave, 2 zeta_roll w_roll M44, 2 zeta_pitch w_pitch M55, M66/T_yaw) with M = M_RB + M_A at the CO, T_surge = T_sway = T_heave = 20 s, T_yaw = 1 s, zeta_roll = 0.3, zeta_pitch = 0.8, w = sqrt(W z_g / M_ii): w_roll = 6.20673, w_pitch = 0.902985 rad/s (derived). These are the U_r = 0 values; damping.hull.linear_fade fades D11 and D22 as PVS does"
  actuation.density: "PVS remus100.py (commit c717e073d7a8, 2025-05-13): rho = 1026 kg/m^3"
  actuation.propeller: "PVS remus100.py: D_prop = 0.14 m, t_prop = 0.1, Va = 0.944 U (wake fraction 0.056), Wageningen B-series fit via MSS (3 blades, blade-area ratio 0.718): J_max = 0.6632, K_T0 = 0.4566, K_Q0 = 0.0700, K_Tmax = 0.1798, K_Qmax = 0.0312; n_max = 1525 rpm (ALLEN00: 2.5 m/s at 1525 rpm, B. Allen, W. S. Vorus, T. Prestero 2000, OCEANS 2000, doi:10.1109/OCEANS.2000.882209); T_n = 1.0 s; PVS divides the propeller torque by 10 on roll ('to match experimental results'): roll_torque_factor 0.1"
  actuation.fins: "PVS remus100.py: S_fin = 0.00665 m^2, A_r = A_s = 2 S_fin = 0.0133 m^2, CL_delta_r = 0.5, CL_delta_s = 0.7, x_r = x_s = -0.8 m (= -L/2), deltaMax = 15 deg, T_delta = 0.1 s; drag C_D = CL_delta delta^2 (PVS's fin drag); span axes -z (rudder) and +y (stern plane) make uvtrack's right-hand deflection equal PVS's delta_r, delta_s sign convention"
  actuation.design_speed: "2.5 m/s, the ALLEN00 / PVS calibration speed at which vehicles/remus100.yaml's generalized-force limits were derived"
  actuation.allocation_floor_speed: "ASSUMED 0.5 m/s (uvtrack's zero-speed rule, docs/actuation.md §3.13.4; not a PVS quantity)"
