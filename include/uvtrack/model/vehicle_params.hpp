// Physical parameters of a vehicle (Fossen 2021 notation). A plain struct; the YAML form lives in
// scenario/, and the physics helpers in model/dynamics.hpp are free functions over it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "uvtrack/common/types.hpp"

namespace uvtrack::model {

/// Which added-mass Coriolis-centripetal terms C_A(nu_r) are kept.
enum class AddedMassCoriolis {
  kFull,    ///< C_A from M_A by Fossen 2021 Thm 3.2 (eq. 3.46 form).
  kNoMunk,  ///< as kFull, but the Munk-moment entries (5,1),(1,5),(5,3),(3,5),(6,1),(1,6),(6,2),(2,6)
            ///< (1-based) are zeroed, as Fossen's remus100.m / remus100.py do.
  kNone,    ///< C_A = 0.
};

/// One hydrodynamic-derivative force term on the right-hand side, SNAME sign convention:
///   tau_hydro[dof] += coeff * prod_k f_k,  f_k = nu_r[index_k] or |nu_r[index_k]|.
/// Example: Prestero's Y_uv = -28.6 kg/m is {dof = sway, coeff = -28.6, factors = {u, v}}.
struct HydroTerm {
  int dof = 0;
  double coeff = 0.0;
  int n_factors = 0;
  std::array<int, 4> index{};       ///< velocity component 0..5 (u v w p q r)
  std::array<bool, 4> absolute{};   ///< factor is |nu_i|
  std::string name;                 ///< e.g. "Y_uv", for provenance tables
};

/// Optional hull terms of Fossen's spheroid-hull AUV model (Python Vehicle Simulator remus100.py
/// and lib/gnc.py, commit c717e073d7a8; MSS remus100.m), which the constant-coefficient damping
/// above can only approximate. All are velocity-only terms of D(nu_r) nu_r, so they move with the
/// damping: dissipative, with exact Jacobians (docs/vehicle_format.md section "hull",
/// docs/vehicle_model.md). Off unless set.
struct HullTerms {
  /// Linear-damping fade: D_lin(i, i) -> D_lin(i, i) exp(-fade_rate U_r) for i in fade_dofs,
  /// U_r = |(u_r, v_r, w_r)| (PVS: D11, D22 times exp(-3 U_r)). Off-diagonal entries unchanged.
  DofMask fade_dofs = DofMask::None();
  double fade_rate = 0.0;  ///< 1/(m/s)

  /// Hull lift and drag as a wing of span b and area S (PVS forceLiftDrag with coeffLiftDrag,
  /// sigma = 0): alpha = atan2(w_r, u_r), CL = CL_alpha alpha, CD = CD_0 + CL^2 / (pi e AR),
  /// AR = b^2 / S, CL_alpha = pi AR / (1 + sqrt(1 + (AR/2)^2)), F = 1/2 rho U_r^2 S C,
  /// X = -cos(alpha) F_D + sin(alpha) F_L, Z = -sin(alpha) F_D - cos(alpha) F_L (right-hand side).
  bool lift_drag = false;
  double ld_density = 0.0;  ///< rho, kg/m^3
  double ld_span = 0.0;     ///< b, m
  double ld_area = 0.0;     ///< S, m^2
  double ld_cd0 = 0.0;      ///< CD_0 (parasitic drag, alpha = 0)
  double ld_oswald = 0.0;   ///< e (Oswald efficiency number)

  /// Cross-flow drag by strip theory (PVS crossFlowDrag): with c = 1/2 rho T Cd_2D and
  /// x_i = -L/2 + i L/n, i = 0..n (n + 1 points, each weighted dx = L/n, as PVS sums them):
  /// Y = -c sum |v_r + x_i r| (v_r + x_i r) dx,  N = -c sum x_i |v_r + x_i r| (v_r + x_i r) dx.
  bool cross_flow = false;
  double cf_density = 0.0;  ///< rho, kg/m^3
  double cf_length = 0.0;   ///< L, m
  double cf_draft = 0.0;    ///< T (the diameter of an axisymmetric hull), m
  double cf_cd2d = 0.0;     ///< 2-D cross-flow drag coefficient (Hoerner)
  int cf_intervals = 0;     ///< n

  /// Multipliers of the lift/drag and cross-flow forces (1 as read; the plant perturbation group
  /// damping.hull draws them, docs/scenario_format.md).
  double ld_gain = 1.0;
  double cf_gain = 1.0;

  bool any() const { return fade_dofs.bits != 0u || lift_drag || cross_flow; }
};

struct VehicleParams {
  std::string name;

  // Rigid body about the body origin CO.
  double mass = 0.0;             ///< kg
  Matrix3 inertia = Matrix3::Zero();  ///< I_CO about CO, kg m^2 (symmetric)
  Vector3 r_g = Vector3::Zero();      ///< CG w.r.t. CO in B, m
  Vector3 r_b = Vector3::Zero();      ///< CB w.r.t. CO in B, m
  double weight = 0.0;           ///< W, N
  double buoyancy = 0.0;         ///< B, N

  /// Added mass M_A (positive definite convention, M_A = -[X_udot ...]).
  Matrix6 M_A = Matrix6::Zero();
  /// Optional override of the rigid-body mass matrix (e.g. papers that print total masses and
  /// no inertia tensor). When all zero, M_RB is built from mass, inertia, r_g (Fossen eq. 3.44).
  Matrix6 M_RB_override = Matrix6::Zero();
  /// True when M_RB also holds hydrodynamic added mass that acts on the translational motion
  /// (papers that print only total, rigid-body + added, masses). Exact without a current; in a
  /// current such a model would apply that added mass to the velocity over ground instead of the
  /// velocity relative to the water, so CheckCurrentSupport refuses it (docs/vehicle_format.md).
  bool includes_added_mass = false;
  AddedMassCoriolis added_mass_coriolis = AddedMassCoriolis::kFull;

  // Damping D(nu_r) nu_r, on the left-hand side (positive = dissipative):
  Matrix6 D_lin = Matrix6::Zero();      ///< linear damping matrix
  Vector6 D_quad = Vector6::Zero();     ///< diagonal quadratic: D_quad_i |nu_i| nu_i
  bool has_coupled_quadratic = false;
  std::array<Matrix6, 6> D_coupled{};  ///< fully coupled quadratic: sum_i |nu_i| D_i nu (seed 000)
  std::vector<HydroTerm> hydro_terms;   ///< right-hand-side derivative terms (SNAME sign)
  HullTerms hull;                       ///< optional nonlinear hull terms (Fossen's AUV model)

  /// DOFs removed exactly from the dynamics (their velocity and acceleration are zero; a locked
  /// rotational DOF also holds its Euler angle, see docs/conventions.md).
  DofMask locked = DofMask::None();
};

}  // namespace uvtrack::model
