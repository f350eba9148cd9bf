// Vehicle file config (docs/vehicle_format.md) and its conversion to model::VehicleParams.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "scenario/archive.hpp"
#include "uvtrack/actuation/registry.hpp"
#include "uvtrack/model/vehicle_params.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::scenario {

struct RigidBodyConfig {
  using IsConfigStruct = void;
  double mass = 0.0;
  std::optional<Matrix3Spec> inertia;  ///< required unless mass_matrix is given
  Vector3 r_g = Vector3::Zero();
  std::optional<Matrix6Spec> mass_matrix;
  /// true: the rigid-body masses also hold the added mass (papers with total masses only); such a
  /// vehicle is refused in a current. Optional so that files without it resolve unchanged.
  std::optional<bool> includes_added_mass;
  template <class A>
  void Serialize(A* a) {
    a->Visit("mass", &mass, kRequired);
    a->Visit("inertia", &inertia);
    a->Visit("r_g", &r_g);
    a->Visit("mass_matrix", &mass_matrix);
    a->Visit("includes_added_mass", &includes_added_mass);
  }
};

struct RestoringConfig {
  using IsConfigStruct = void;
  double weight = 0.0;
  double buoyancy = 0.0;
  Vector3 r_b = Vector3::Zero();
  template <class A>
  void Serialize(A* a) {
    a->Visit("weight", &weight, kRequired);
    a->Visit("buoyancy", &buoyancy, kRequired);
    a->Visit("r_b", &r_b);
  }
};

struct HydroTermConfig {
  using IsConfigStruct = void;
  std::string name;
  std::string dof;
  double coeff = 0.0;
  std::vector<std::string> factors;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("dof", &dof, kRequired);
    a->Visit("coeff", &coeff, kRequired);
    a->Visit("factors", &factors, kRequired);
  }
};

/// damping.hull (model::HullTerms; docs/vehicle_format.md, "Hull terms").
struct LinearFadeConfig {
  using IsConfigStruct = void;
  std::vector<std::string> dofs;
  double rate = 0.0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("dofs", &dofs, kRequired);
    a->Visit("rate", &rate, kRequired);
  }
};

struct LiftDragConfig {
  using IsConfigStruct = void;
  double density = 0.0;
  double span = 0.0;
  double area = 0.0;
  double cd0 = 0.0;
  double oswald = 0.0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("density", &density, kRequired);
    a->Visit("span", &span, kRequired);
    a->Visit("area", &area, kRequired);
    a->Visit("cd0", &cd0, kRequired);
    a->Visit("oswald", &oswald, kRequired);
  }
};

struct CrossFlowConfig {
  using IsConfigStruct = void;
  double density = 0.0;
  double length = 0.0;
  double draft = 0.0;
  double cd_2d = 0.0;
  int intervals = 0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("density", &density, kRequired);
    a->Visit("length", &length, kRequired);
    a->Visit("draft", &draft, kRequired);
    a->Visit("cd_2d", &cd_2d, kRequired);
    a->Visit("intervals", &intervals, kRequired);
  }
};

struct HullConfig {
  using IsConfigStruct = void;
  std::optional<LinearFadeConfig> linear_fade;
  std::optional<LiftDragConfig> lift_drag;
  std::optional<CrossFlowConfig> cross_flow;
  template <class A>
  void Serialize(A* a) {
    a->Visit("linear_fade", &linear_fade);
    a->Visit("lift_drag", &lift_drag);
    a->Visit("cross_flow", &cross_flow);
  }
};

struct DampingConfig {
  using IsConfigStruct = void;
  Matrix6Spec linear;
  Vector6 quadratic = Vector6::Zero();
  std::optional<std::vector<Matrix6Spec>> coupled_quadratic;
  std::vector<HydroTermConfig> terms;
  std::optional<HullConfig> hull;
  template <class A>
  void Serialize(A* a) {
    a->Visit("linear", &linear);
    a->Visit("quadratic", &quadratic);
    a->Visit("coupled_quadratic", &coupled_quadratic);
    a->Visit("terms", &terms);
    a->Visit("hull", &hull);
  }
};

struct VehicleConfig {
  using IsConfigStruct = void;
  std::string name;
  std::string description;
  std::map<std::string, std::string> sources;
  RigidBodyConfig rigid_body;
  RestoringConfig restoring;
  Matrix6Spec added_mass;
  std::string added_mass_coriolis = "full";
  DampingConfig damping;
  std::vector<std::string> locked_dofs;
  std::optional<actuation::ActuationSpec> actuation;  ///< the vehicle's default actuation
  std::map<std::string, std::string> provenance;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("description", &description, kRequired);
    a->Visit("sources", &sources, kRequired);
    a->Visit("rigid_body", &rigid_body, kRequired);
    a->Visit("restoring", &restoring, kRequired);
    a->Visit("added_mass", &added_mass);
    a->Visit("added_mass_coriolis", &added_mass_coriolis);
    a->Visit("damping", &damping);
    a->Visit("locked_dofs", &locked_dofs);
    a->Visit("actuation", &actuation);
    a->Visit("provenance", &provenance, kRequired);
  }
};

/// Converts and validates (names, DOFs, physics); errors point at the key via `map`.
model::VehicleParams ToVehicleParams(const VehicleConfig& c, const SourceMap& map, const std::string& root);

/// Numeric leaf key paths of a vehicle config (relative), for the provenance check; also
/// rigid_body.includes_added_mass when it is true (a modelling statement that needs a source).
std::vector<std::string> NumericKeyPaths(const VehicleConfig& c);
/// Keys not covered by a provenance entry (equal or prefix).
std::vector<std::string> MissingProvenance(const VehicleConfig& c);

/// Fails at `environment.current` (model::CheckCurrentSupport's reason) when the scenario's current
/// is not identically zero and the plant vehicle may not be simulated in one.
void CheckVehicleInCurrent(const model::VehicleParams& plant, const EnvironmentSpec& environment,
                           const SourceMap& map);

DofMask ParseDofList(const std::vector<std::string>& names, const SourceMap& map, const std::string& path);

}  // namespace uvtrack::scenario
