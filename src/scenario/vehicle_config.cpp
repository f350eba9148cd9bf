#include "scenario/vehicle_config.hpp"

#include <cmath>

#include "scenario/scenario_config.hpp"
#include "uvtrack/model/vehicle_model.hpp"

namespace uvtrack::scenario {

namespace {
std::string Join(const std::string& root, const std::string& key) { return root.empty() ? key : root + "." + key; }
}  // namespace

DofMask ParseDofList(const std::vector<std::string>& names, const SourceMap& map, const std::string& path) {
  DofMask m;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int d = DofFromName(names[i]);
    if (d < 0) {
      map.Fail(path + "[" + std::to_string(i) + "]",
               "unknown DOF '" + names[i] + "'; use surge, sway, heave, roll, pitch or yaw");
    }
    if (m.has(d)) map.Fail(path + "[" + std::to_string(i) + "]", "DOF '" + names[i] + "' listed twice");
    m.set(d);
  }
  return m;
}

model::VehicleParams ToVehicleParams(const VehicleConfig& c, const SourceMap& map, const std::string& root) {
  model::VehicleParams p;
  p.name = c.name;
  p.mass = c.rigid_body.mass;
  if (c.rigid_body.inertia) {
    p.inertia = c.rigid_body.inertia->value;
  } else if (!c.rigid_body.mass_matrix) {
    map.Fail(Join(root, "rigid_body"), "give rigid_body.inertia (3-list or 3x3, about CO) or a full rigid_body.mass_matrix");
  }
  p.r_g = c.rigid_body.r_g;
  if (c.rigid_body.mass_matrix) p.M_RB_override = c.rigid_body.mass_matrix->value;
  p.includes_added_mass = c.rigid_body.includes_added_mass.value_or(false);
  p.weight = c.restoring.weight;
  p.buoyancy = c.restoring.buoyancy;
  p.r_b = c.restoring.r_b;
  p.M_A = c.added_mass.value;
  if (c.added_mass_coriolis == "full") {
    p.added_mass_coriolis = model::AddedMassCoriolis::kFull;
  } else if (c.added_mass_coriolis == "no_munk") {
    p.added_mass_coriolis = model::AddedMassCoriolis::kNoMunk;
  } else if (c.added_mass_coriolis == "none") {
    p.added_mass_coriolis = model::AddedMassCoriolis::kNone;
  } else {
    map.Fail(Join(root, "added_mass_coriolis"),
             "unknown value '" + c.added_mass_coriolis + "'; use full, no_munk or none");
  }
  p.D_lin = c.damping.linear.value;
  p.D_quad = c.damping.quadratic;
  if (c.damping.coupled_quadratic) {
    const auto& cq = *c.damping.coupled_quadratic;
    if (cq.size() != 6) {
      map.Fail(Join(root, "damping.coupled_quadratic"),
               "expected 6 matrices D_1..D_6 (one per velocity component), got " + std::to_string(cq.size()));
    }
    p.has_coupled_quadratic = true;
    for (int i = 0; i < 6; ++i) p.D_coupled[i] = cq[i].value;
  }
  for (std::size_t i = 0; i < c.damping.terms.size(); ++i) {
    const auto& t = c.damping.terms[i];
    const std::string tp = Join(root, "damping.terms[" + std::to_string(i) + "]");
    model::HydroTerm h;
    h.name = t.name;
    h.dof = DofFromName(t.dof);
    if (h.dof < 0) map.Fail(tp + ".dof", "unknown DOF '" + t.dof + "'; use surge, sway, heave, roll, pitch or yaw");
    h.coeff = t.coeff;
    if (t.factors.empty() || t.factors.size() > 4) {
      map.Fail(tp + ".factors", "a term needs 1 to 4 velocity factors (u v w p q r, or |u| ...)");
    }
    h.n_factors = static_cast<int>(t.factors.size());
    for (std::size_t k = 0; k < t.factors.size(); ++k) {
      std::string f = t.factors[k];
      bool abs = false;
      if (f.size() >= 3 && f.front() == '|' && f.back() == '|') {
        abs = true;
        f = f.substr(1, f.size() - 2);
      }
      const int idx = NuIndexFromSymbol(f);
      if (idx < 0) {
        map.Fail(tp + ".factors[" + std::to_string(k) + "]",
                 "unknown velocity factor '" + t.factors[k] + "'; use u, v, w, p, q, r or |u| ... |r|");
      }
      h.index[k] = idx;
      h.absolute[k] = abs;
    }
    p.hydro_terms.push_back(h);
  }
  if (c.damping.hull) {  // values are checked with the rest of the physics (model::CheckVehicleParams)
    const HullConfig& h = *c.damping.hull;
    const std::string hp = Join(root, "damping.hull");
    if (h.linear_fade) {
      p.hull.fade_dofs = ParseDofList(h.linear_fade->dofs, map, hp + ".linear_fade.dofs");
      if (p.hull.fade_dofs.bits == 0u) map.Fail(hp + ".linear_fade.dofs", "list at least one DOF (e.g. [surge, sway])");
      p.hull.fade_rate = h.linear_fade->rate;
    }
    if (h.lift_drag) {
      const LiftDragConfig& l = *h.lift_drag;
      p.hull.lift_drag = true;
      p.hull.ld_density = l.density;
      p.hull.ld_span = l.span;
      p.hull.ld_area = l.area;
      p.hull.ld_cd0 = l.cd0;
      p.hull.ld_oswald = l.oswald;
    }
    if (h.cross_flow) {
      const CrossFlowConfig& x = *h.cross_flow;
      p.hull.cross_flow = true;
      p.hull.cf_density = x.density;
      p.hull.cf_length = x.length;
      p.hull.cf_draft = x.draft;
      p.hull.cf_cd2d = x.cd_2d;
      p.hull.cf_intervals = x.intervals;
    }
  }
  p.locked = ParseDofList(c.locked_dofs, map, Join(root, "locked_dofs"));
  for (const auto& issue : model::CheckVehicleParams(p)) {
    map.Fail(Join(root, issue.key), issue.message);
  }
  return p;
}

std::vector<std::string> NumericKeyPaths(const VehicleConfig& c) {
  std::vector<std::string> k = {"rigid_body.mass", "restoring.weight", "restoring.buoyancy"};
  if (c.rigid_body.inertia) k.push_back("rigid_body.inertia");
  if (!c.rigid_body.r_g.isZero(0.0)) k.push_back("rigid_body.r_g");
  if (c.rigid_body.mass_matrix) k.push_back("rigid_body.mass_matrix");
  if (c.rigid_body.includes_added_mass.value_or(false)) k.push_back("rigid_body.includes_added_mass");
  if (!c.restoring.r_b.isZero(0.0)) k.push_back("restoring.r_b");
  if (!c.added_mass.value.isZero(0.0)) k.push_back("added_mass");
  if (!c.damping.linear.value.isZero(0.0)) k.push_back("damping.linear");
  if (!c.damping.quadratic.isZero(0.0)) k.push_back("damping.quadratic");
  if (c.damping.coupled_quadratic) k.push_back("damping.coupled_quadratic");
  for (const auto& t : c.damping.terms) k.push_back("damping.terms." + t.name);
  if (c.damping.hull) {
    if (c.damping.hull->linear_fade) k.push_back("damping.hull.linear_fade");
    if (c.damping.hull->lift_drag) k.push_back("damping.hull.lift_drag");
    if (c.damping.hull->cross_flow) k.push_back("damping.hull.cross_flow");
  }
  if (c.actuation) {
    using Dynamics = actuation::ThrusterParams::Dynamics;
    if (const auto* gf = std::get_if<actuation::GeneralizedForceSpec>(&*c.actuation)) {
      for (const auto& [dof, r] : gf->limits) k.push_back("actuation.limits." + dof);
      for (const auto& [dof, r] : gf->rate_limits) k.push_back("actuation.rate_limits." + dof);
    } else if (std::holds_alternative<actuation::FinsPropellerSpec>(*c.actuation)) {
      for (const char* key : {"actuation.density", "actuation.propeller", "actuation.fins", "actuation.design_speed",
                              "actuation.allocation_floor_speed"}) {
        k.push_back(key);
      }
    } else {
      const auto& th = std::get<actuation::ThrusterParams>(*c.actuation);
      k.push_back("actuation.thrusters");
      if (!th.weights.empty()) k.push_back("actuation.weights");
      const bool physical = th.dynamics == Dynamics::kOneState || th.dynamics == Dynamics::kTwoState;
      if (th.dynamics != Dynamics::kNone && !physical) k.push_back("actuation.time_constant");
      if (th.dynamics == Dynamics::kPropellerSpeed || th.dynamics == Dynamics::kOneState) {
        k.push_back("actuation.thrust_coefficient");
      }
      // The physical thruster models' parameters (docs/actuation.md §3.12), each when given.
      const std::pair<const char*, const std::optional<double>*> physical_keys[] = {
          {"rotor_inertia", &th.rotor_inertia},       {"torque_coefficient", &th.torque_coefficient},
          {"viscous_friction", &th.viscous_friction}, {"coulomb_friction", &th.coulomb_friction},
          {"static_friction", &th.static_friction},   {"fluid_density", &th.fluid_density},
          {"blade_area", &th.blade_area},             {"section_radius", &th.section_radius},
          {"blade_pitch", &th.blade_pitch},           {"lift_coefficient", &th.lift_coefficient},
          {"drag_coefficient", &th.drag_coefficient}, {"fluid_mass", &th.fluid_mass},
          {"fluid_drag", &th.fluid_drag}};
      for (const auto& [key, value] : physical_keys) {
        if (physical && value->has_value()) k.push_back(std::string("actuation.") + key);
      }
      if (th.reversal_threshold > 0.0) k.push_back("actuation.reversal_threshold");
      if (th.deadband > 0.0) k.push_back("actuation.deadband");
    }
  }
  return k;
}

void CheckVehicleInCurrent(const model::VehicleParams& plant, const EnvironmentSpec& environment,
                           const SourceMap& map) {
  if (!uvtrack::environment::MayBeNonZero(environment.current)) return;
  const model::CurrentSupport support = model::CheckCurrentSupport(plant);
  if (!support.supported) map.Fail("environment.current", support.reason);
}

std::vector<std::string> MissingProvenance(const VehicleConfig& c) {
  std::vector<std::string> missing;
  for (const auto& key : NumericKeyPaths(c)) {
    bool covered = false;
    for (const auto& [pk, src] : c.provenance) {
      if (src.empty()) continue;
      if (key == pk || (key.size() > pk.size() && key.compare(0, pk.size(), pk) == 0 && key[pk.size()] == '.')) {
        covered = true;
        break;
      }
    }
    if (!covered) missing.push_back(key);
  }
  return missing;
}

}  // namespace uvtrack::scenario
