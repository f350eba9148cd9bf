// Plant perturbation: the truth a run simulates is the nominal vehicle with chosen parameter groups
// scaled by seeded random factors (docs/scenario_format.md §5). Drawn per run from the run's seed
// (scenario::Realize), so a Monte Carlo campaign gets a different plant per seed and the same plant
// for the same seed.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "uvtrack/common/serialize.hpp"
#include "uvtrack/model/vehicle_params.hpp"

namespace uvtrack::model {

struct PerturbationSpec {
  /// Each chosen entry is scaled by 1 + U(-fraction, fraction), independently; 0 <= fraction < 1.
  double fraction = 0.0;
  /// Parameter groups: mass, inertia, added_mass, damping.linear, damping.quadratic,
  /// damping.coupled_quadratic, damping.terms, damping.hull (the hull's lift/drag and cross-flow
  /// forces, one factor each), weight, buoyancy, r_g, r_b (each at most once).
  std::vector<std::string> parameters;
  /// Fixed seed of the draw; none = the run's seed.
  std::optional<std::uint64_t> seed;
  template <class A>
  void Serialize(A* a) {
    a->Visit("fraction", &fraction, kRequired);
    a->Visit("parameters", &parameters, kRequired);
    a->Visit("seed", &seed);
  }
};

/// One realised factor, e.g. {"added_mass[2]", 1.034}.
using PerturbationFactors = std::vector<std::pair<std::string, double>>;

/// Checks a PerturbationSpec without drawing. Throws uvtrack::Error with key() "fraction" or
/// "parameters[k]" (unknown or repeated group).
void ValidatePerturbation(const PerturbationSpec& spec);

/// The nominal vehicle with the perturbation drawn from `seed` (mt19937_64, uniform factors in the
/// order of spec.parameters; within a group in index order). Symmetric matrices are scaled as
/// D A D with D = diag(sqrt(f)), which keeps them positive definite. Throws uvtrack::Error as
/// ValidatePerturbation, or when the perturbed plant is not physical (CheckVehicleParams).
VehicleParams PerturbVehicle(const VehicleParams& nominal, const PerturbationSpec& spec, std::uint64_t seed,
                             PerturbationFactors* factors = nullptr);

}  // namespace uvtrack::model
