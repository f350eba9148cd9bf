// The actuation registry (registry.hpp): one Registration per ActuationSpec alternative.
//
// To add an actuation type: its spec struct (kType + Serialize) and class in a header of this
// folder, the struct in the ActuationSpec list, and a Registration below. docs/actuation.md §7
// "How to add an actuation" walks through it.
#include "uvtrack/actuation/registry.hpp"

#include <array>
#include <cmath>
#include <type_traits>

namespace uvtrack::actuation {
namespace {

/// The primary template is only declared: an ActuationSpec alternative without a specialization
/// below is an incomplete type, which the static_assert after the list reports.
template <class Spec>
struct Registration;

ThrusterSpec Thruster(std::string name, Vector3 position, Vector3 direction, double f_min, double f_max) {
  ThrusterSpec s;
  s.name = std::move(name);
  s.position = position;
  s.direction = direction;
  s.f_min = f_min;
  s.f_max = f_max;
  return s;
}

// ---------------------------------------------------------------- the registrations

template <>
struct Registration<GeneralizedForceSpec> {
  static constexpr std::string_view kSummary =
      "generalized force applied directly on the listed DOFs, with per-DOF limits and slew-rate limits";
  static constexpr std::string_view kDoc = "docs/actuation.md";
  static std::shared_ptr<const Actuation> Build(const GeneralizedForceSpec& s, const ActuationBuildContext& ctx) {
    return std::make_shared<GeneralizedForceActuation>(s.ToParams(), ctx.control_period);
  }
  static std::vector<ActuationExample> Examples() {
    GeneralizedForceSpec remus;  // vehicles/remus100.yaml
    remus.dofs = {"surge", "pitch", "yaw"};
    remus.limits = {{"surge", {-41.20, 41.20}}, {"pitch", {-6.252, 6.252}}, {"yaw", {-4.466, 4.466}}};
    GeneralizedForceSpec prestero;  // vehicles/remus100_prestero.yaml
    prestero.dofs = {"surge", "pitch", "yaw"};
    prestero.limits = {{"surge", {-4.00, 4.00}}, {"pitch", {-3.84, 3.84}}, {"yaw", {-3.84, 3.84}}};
    GeneralizedForceSpec five_dof;  // vehicles/seed3_auv.yaml, vehicles/seed4_auv.yaml: no limits
    five_dof.dofs = {"surge", "pitch", "yaw"};
    GeneralizedForceSpec rov4;  // scenarios/studies/jhu-ambc/reftraj2_pd.yaml
    rov4.dofs = {"surge", "sway", "heave", "yaw"};
    GeneralizedForceSpec slew = remus;  // REMUS 100 limits with slew-rate limits (an option check)
    slew.rate_limits = {{"surge", 40.0}, {"pitch", 10.0}, {"yaw", 8.0}};
    GeneralizedForceSpec asymmetric;  // every DOF limited, asymmetric, two with a slew limit
    asymmetric.limits = {{"surge", {-80, 100}}, {"sway", {-100, 100}}, {"heave", {-120, 150}},
                         {"roll", {-20, 20}},   {"pitch", {-25, 20}},  {"yaw", {-30, 35}}};
    asymmetric.rate_limits = {{"heave", 300.0}, {"yaw", 50.0}};
    return {{"remus100", remus, "remus100", true},
            {"remus100_prestero", prestero, "remus100_prestero", true},
            {"seed3_auv", five_dof, "seed3_auv", true},
            {"jhu_rov", GeneralizedForceSpec{}, "jhu_rov", true},
            {"jhu_rov_4dof", rov4, "jhu_rov"},
            {"remus100_rate_limited", slew, "remus100"},
            {"bluerov2_heavy_6dof_asymmetric", asymmetric, "bluerov2_heavy"}};
  }
};

template <>
struct Registration<ThrusterParams> {
  static constexpr std::string_view kSummary =
      "fixed thrusters: weighted least-norm allocation, clip/scale/redistribute saturation, deadband, "
      "first-order, propeller-speed, one-state or two-state (propeller + axial flow) dynamics, reversal stiction";
  static constexpr std::string_view kDoc = "docs/actuation.md";
  static std::shared_ptr<const Actuation> Build(const ThrusterParams& p, const ActuationBuildContext&) {
    return std::make_shared<ThrusterActuation>(p);
  }
  static std::vector<ActuationExample> Examples() {
    using Saturation = ThrusterParams::Saturation;
    using Dynamics = ThrusterParams::Dynamics;
    ThrusterParams bluerov;  // vehicles/bluerov2_heavy.yaml (von Benzon et al. 2022)
    bluerov.thrusters = {Thruster("T1", {0.156, 0.111, 0.085}, {0.7071, -0.7071, 0}, -30.4, 30.4),
                         Thruster("T2", {0.156, -0.111, 0.085}, {0.7071, 0.7071, 0}, -30.4, 30.4),
                         Thruster("T3", {-0.156, 0.111, 0.085}, {-0.7071, -0.7071, 0}, -30.4, 30.4),
                         Thruster("T4", {-0.156, -0.111, 0.085}, {-0.7071, 0.7071, 0}, -30.4, 30.4),
                         Thruster("T5", {0.120, 0.218, 0}, {0, 0, -1}, -30.4, 30.4),
                         Thruster("T6", {0.120, -0.218, 0}, {0, 0, -1}, -30.4, 30.4),
                         Thruster("T7", {-0.120, 0.218, 0}, {0, 0, -1}, -30.4, 30.4),
                         Thruster("T8", {-0.120, -0.218, 0}, {0, 0, -1}, -30.4, 30.4)};
    bluerov.saturation = Saturation::kClip;
    bluerov.dynamics = Dynamics::kFirstOrder;
    bluerov.time_constant = 0.0287;
    ThrusterParams redistribute = bluerov;  // the dominant-pole lag, docs/vehicles/bluerov2_heavy.md §3
    redistribute.saturation = Saturation::kRedistribute;
    redistribute.time_constant = 0.076;
    ThrusterParams bluerov_scale = bluerov;  // ideal thrusters, direction-keeping saturation
    bluerov_scale.saturation = Saturation::kScale;
    bluerov_scale.dynamics = Dynamics::kNone;

    ThrusterParams rexrov;  // vehicles/rexrov.yaml
    rexrov.thrusters = {
        Thruster("T0", {-0.890895, -0.334385, -0.528822}, {0.159743, 0.213610, -0.963770}, -2000, 2000),
        Thruster("T1", {-0.890895, 0.334385, -0.528822}, {0.159743, -0.213610, -0.963770}, -2000, 2000),
        Thruster("T2", {0.890895, -0.334385, -0.528822}, {-0.159743, 0.213610, -0.963770}, -2000, 2000),
        Thruster("T3", {0.890895, 0.334385, -0.528822}, {-0.159743, -0.213610, -0.963770}, -2000, 2000),
        Thruster("T4", {-0.412125, -0.505415, -0.129}, {0.707107, -0.707107, 0}, -2000, 2000),
        Thruster("T5", {-0.412125, 0.505415, -0.129}, {0.707107, 0.707107, 0}, -2000, 2000),
        Thruster("T6", {0.412125, -0.505415, -0.129}, {-0.707107, -0.707107, 0}, -2000, 2000),
        Thruster("T7", {0.412125, 0.505415, -0.129}, {-0.707107, 0.707107, 0}, -2000, 2000)};
    rexrov.saturation = Saturation::kScale;
    rexrov.dynamics = Dynamics::kFirstOrder;
    rexrov.time_constant = 0.05;

    ThrusterParams jhu;  // vehicles/actuation/jhu_rov_thrusters.yaml as shipped ("ideal" thrusters)
    jhu.thrusters = {Thruster("surge_port", {-0.4, -0.3, 0.0}, {1, 0, 0}, -250, 250),
                     Thruster("surge_stbd", {-0.4, 0.3, 0.0}, {1, 0, 0}, -250, 250),
                     Thruster("vert_fore", {0.45, 0.0, 0.0}, {0, 0, 1}, -250, 250),
                     Thruster("vert_aft", {-0.45, 0.0, 0.0}, {0, 0, 1}, -250, 250),
                     Thruster("lat_upper", {0.0, 0.0, -0.25}, {0, 1, 0}, -250, 250),
                     Thruster("lat_lower", {0.0, 0.0, 0.25}, {0, 1, 0}, -250, 250)};
    jhu.saturation = Saturation::kScale;
    jhu.time_constant = 0.1;
    jhu.thrust_coefficient = 0.011;
    ThrusterParams jhu_real = jhu;  // + actuation_overrides of the jhu-ambc study's "real" cases
    jhu_real.dynamics = Dynamics::kPropellerSpeed;
    jhu_real.reversal_threshold = 5.0;

    return {{"bluerov2_heavy", bluerov, "bluerov2_heavy", true},
            {"bluerov2_heavy_redistribute", redistribute, "bluerov2_heavy"},
            {"bluerov2_heavy_scale_ideal", bluerov_scale, "bluerov2_heavy"},
            {"rexrov", rexrov, "rexrov", true},
            {"jhu_rov_thrusters", jhu, "jhu_rov"},
            {"jhu_rov_thrusters_real", jhu_real, "jhu_rov"}};
  }
};

template <>
struct Registration<FinsPropellerSpec> {
  static constexpr std::string_view kSummary =
      "stern propeller (Wageningen-fit K_T/K_Q line, first-order speed lag) and individual control fins "
      "(lift/drag, servo lag, stall), speed-dependent allocation, design-speed constraint set";
  static constexpr std::string_view kDoc = "docs/actuation.md";
  static std::shared_ptr<const Actuation> Build(const FinsPropellerSpec& s, const ActuationBuildContext&) {
    return std::make_shared<FinsPropellerActuation>(s);
  }
  static std::vector<ActuationExample> Examples() {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    // REMUS 100 after T. I. Fossen, Python Vehicle Simulator, vehicles/remus100.py, commit
    // c717e073d7a8 (2025-05-13): vehicles/actuation/remus100_fins_cross.yaml. The rudder pair and
    // the stern-plane pair are one fin each of twice the fin area on the x axis (PVS's form).
    FinsPropellerSpec cross;
    cross.density = 1026.0;
    PropellerSpec& p = cross.propeller;
    p.diameter = 0.14;
    p.K_T0 = 0.4566;
    p.K_Q0 = 0.0700;
    p.K_Tmax = 0.1798;
    p.K_Qmax = 0.0312;
    p.J_max = 0.6632;
    p.wake_fraction = 0.056;
    p.thrust_deduction = 0.1;
    p.n_max_rpm = 1525.0;
    p.time_constant = 1.0;
    p.roll_torque_factor = 0.1;
    auto fin = [&](std::string name, Vector3 r, Vector3 s, double area, double cl) {
      FinSpec f;
      f.name = std::move(name);
      f.position = r;
      f.span_axis = s;
      f.area = area;
      f.lift_slope = cl;
      f.max_angle = 15.0 * kDeg;
      f.time_constant = 0.1;
      return f;
    };
    const double s_fin = 0.00665;
    cross.fins = {fin("rudder", {-0.8, 0.0, 0.0}, {0.0, 0.0, -1.0}, 2.0 * s_fin, 0.5),
                  fin("stern_plane", {-0.8, 0.0, 0.0}, {0.0, 1.0, 0.0}, 2.0 * s_fin, 0.7)};
    cross.layout = FinsPropellerSpec::Layout::kCross;
    cross.inflow = FinsPropellerSpec::Inflow::kNone;
    cross.force_directions = FinsPropellerSpec::ForceDirections::kBody;
    cross.design_speed = 2.5;
    cross.allocation_floor_speed = 0.5;

    // The same propeller and fins with the fins' own flow (angle of attack, damping), flow-aligned
    // forces and a 20 deg stall (an option check, not a published configuration).
    FinsPropellerSpec local = cross;
    local.inflow = FinsPropellerSpec::Inflow::kLocal;
    local.force_directions = FinsPropellerSpec::ForceDirections::kFlow;
    for (FinSpec& f : local.fins) f.stall_angle = 20.0 * kDeg;

    // vehicles/actuation/remus100_fins_x.yaml: four independent fins in an X at 45 deg (ASSUMED
    // geometry: the PVS fin area and x station, centre of pressure 0.1 m off the axis, the mean of
    // PVS's two lift slopes), with assumed servo and propeller rate limits.
    FinsPropellerSpec x = cross;
    x.layout = FinsPropellerSpec::Layout::kX;
    x.force_directions = FinsPropellerSpec::ForceDirections::kFlow;
    x.propeller.rate_limit_rpm_per_s = 1000.0;
    x.fins.clear();
    const char* names[4] = {"fin_lower_stbd", "fin_lower_port", "fin_upper_port", "fin_upper_stbd"};
    for (int i = 0; i < 4; ++i) {
      const double phi = (45.0 + 90.0 * i) * kDeg;  // from +y towards +z (down)
      const Vector3 radial(0.0, std::cos(phi), std::sin(phi));
      FinSpec f = fin(names[i], Vector3(-0.8, 0.0, 0.0) + 0.1 * radial, radial, s_fin, 0.6);
      f.stall_angle = 20.0 * kDeg;
      f.rate_limit = 1.0;
      x.fins.push_back(f);
    }
    auto example = [](std::string name, FinsPropellerSpec spec) {
      ActuationExample e;
      e.name = std::move(name);
      e.spec = std::move(spec);
      e.vehicle = "remus100";
      e.vehicle_default = false;
      e.control_period = 0.02;
      e.nu_r = Vector6::Zero();
      e.nu_r[0] = std::get<FinsPropellerSpec>(e.spec).design_speed;
      return e;
    };
    return {example("remus100_fins_cross", cross), example("remus100_fins_x", x),
            example("remus100_fins_cross_local_inflow", local)};
  }
};

// ---------------------------------------------------------------- the checks over the list

using Table = registry::RegistryTable<Registration, ActuationSpec>;
static_assert(Table::kComplete,
              "an ActuationSpec alternative is not registered: add a Registration<> for it in src/actuation/registry.cpp");

constexpr auto kInfo = Table::Infos();

}  // namespace

std::span<const ComponentTypeInfo> ActuationTypes() { return kInfo; }

const ComponentTypeInfo& TypeInfoOf(const ActuationSpec& spec) { return ActuationTypes()[spec.index()]; }

const ComponentTypeInfo* FindActuationType(std::string_view tag) { return FindComponentType(ActuationTypes(), tag); }

std::shared_ptr<const Actuation> BuildActuation(const ActuationSpec& spec, const ActuationBuildContext& ctx) {
  return std::visit(
      [&](const auto& s) -> std::shared_ptr<const Actuation> {
        return Registration<std::decay_t<decltype(s)>>::Build(s, ctx);
      },
      spec);
}

std::vector<ActuationExample> ActuationExamples() { return Table::Examples<ActuationExample>(); }

}  // namespace uvtrack::actuation
