// The current and disturbance registries: the ONE list of each kind (docs/design.md "Registries",
// docs/environment.md §4).
//
// Every type is the library's parameter struct (environment.hpp: a static kType tag and a
// Serialize() field list) and one Registration in src/environment/registry.cpp (summary, docs
// page, whether it is stochastic, how it is built, example configurations). The scenario format,
// `uvtrack list currents` / `uvtrack list disturbances`, the conformance battery and the benchmarks
// all enumerate these lists; dispatch is a std::visit, and registry.cpp static_asserts that every
// alternative is registered, so a type added here without a Registration does not compile.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "uvtrack/common/registry.hpp"
#include "uvtrack/environment/environment.hpp"

namespace uvtrack::environment {

// ---------------------------------------------------------------- currents

#ifdef UVTRACK_ENVIRONMENT_REGISTRY_COMPILE_FAIL_PROBE
/// Only for the compile-fail tests: a type in each list without a Registration.
struct UnregisteredCurrentProbe {
  static constexpr std::string_view kType = "unregistered_current_probe";
  template <class A>
  void Serialize(A*) {}
};
struct UnregisteredDisturbanceProbe {
  static constexpr std::string_view kType = "unregistered_disturbance_probe";
  template <class A>
  void Serialize(A*) {}
};
#define UVTRACK_CURRENT_PROBE_ALTERNATIVE , UnregisteredCurrentProbe
#define UVTRACK_DISTURBANCE_PROBE_ALTERNATIVE , UnregisteredDisturbanceProbe
#else
#define UVTRACK_CURRENT_PROBE_ALTERNATIVE
#define UVTRACK_DISTURBANCE_PROBE_ALTERNATIVE
#endif

/// Every registered current type, as the struct its configuration is read into.
using CurrentSpec = std::variant<NoCurrentParams, ConstantCurrentParams, TimeVaryingCurrentParams,
                                 GaussMarkovCurrentParams UVTRACK_CURRENT_PROBE_ALTERNATIVE>;

struct CurrentTypeInfo : ComponentTypeInfo {
  bool stochastic = false;  ///< draws from the run seed (the same seed gives the same sequence)
};

/// One entry per CurrentSpec alternative, in the variant's order.
std::span<const CurrentTypeInfo> CurrentTypes();
const CurrentTypeInfo& TypeInfoOf(const CurrentSpec& spec);
const CurrentTypeInfo* FindCurrentType(std::string_view tag);

/// Builds the current. Throws uvtrack::Error on invalid parameters (Error::key() names the field
/// relative to the spec, e.g. "speed.mu" or "north[0].omega").
std::shared_ptr<const CurrentModel> BuildCurrent(const CurrentSpec& spec);

/// False when the configured current is zero at every time and in every run (type none, a zero
/// constant, a time-varying current with zero mean and amplitudes, a Gauss-Markov speed with zero
/// mean and sigma): such a current may be used with a vehicle whose added mass is lumped.
bool MayBeNonZero(const CurrentSpec& spec);

/// A configuration of a registered type, for the conformance battery, the benchmarks and the docs.
struct CurrentExample {
  std::string name;
  CurrentSpec spec;
};
/// At least one example for every registered type.
std::vector<CurrentExample> CurrentExamples();

// ---------------------------------------------------------------- disturbances

/// Every registered disturbance type, as the struct its configuration is read into.
using DisturbanceSpec = std::variant<DisturbanceTerm, GaussMarkovDisturbanceParams,
                                     WaveDisturbanceParams UVTRACK_DISTURBANCE_PROBE_ALTERNATIVE>;

/// The alternative an `environment.disturbances` entry without a `type:` key is read as (and
/// written as, without the key): the constant + sinusoid term every scenario used before the
/// registry.
using DefaultDisturbance = DisturbanceTerm;

struct DisturbanceTypeInfo : ComponentTypeInfo {
  bool stochastic = false;  ///< draws from the run seed (the same seed gives the same sequence)
};

/// One entry per DisturbanceSpec alternative, in the variant's order.
std::span<const DisturbanceTypeInfo> DisturbanceTypes();
const DisturbanceTypeInfo& TypeInfoOf(const DisturbanceSpec& spec);
const DisturbanceTypeInfo* FindDisturbanceType(std::string_view tag);

/// Builds the disturbance. Throws uvtrack::Error on invalid parameters (Error::key() names the
/// field relative to the spec, e.g. "t_end").
std::shared_ptr<const DisturbanceModel> BuildDisturbance(const DisturbanceSpec& spec);

/// A configuration of a registered type, for the conformance battery, the benchmarks and the docs.
struct DisturbanceExample {
  std::string name;
  DisturbanceSpec spec;
};
/// At least one example for every registered type.
std::vector<DisturbanceExample> DisturbanceExamples();

}  // namespace uvtrack::environment
