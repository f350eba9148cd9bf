// The nominal-model fields shared by model-based controller configs.
#pragma once

#include <optional>
#include <string>

#include "scenario/archive.hpp"

namespace uvtrack::scenario {

/// Where a model-based controller's nominal model comes from. Default: the scenario's vehicle as
/// described (never the perturbed plant).
struct NominalModelFields {
  std::optional<std::string> nominal_vehicle;  ///< another vehicle name or path
  YAML::Node nominal_overrides;                ///< partial vehicle mapping merged into the nominal
  template <class A>
  void SerializeNominal(A* a) {
    a->Visit("nominal_vehicle", &nominal_vehicle);
    a->Visit("nominal_overrides", &nominal_overrides);
  }
};

}  // namespace uvtrack::scenario
