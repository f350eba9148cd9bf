// The current and disturbance registries (registry.hpp): one Registration per alternative.
//
// To add a disturbance type: its Params struct (kType + Serialize) and model class in
// environment.hpp / environment.cpp, the struct in the DisturbanceSpec list, and a Registration
// below. docs/environment.md "How to add a disturbance model" walks through it.
#include "uvtrack/environment/registry.hpp"

#include <array>
#include <type_traits>

namespace uvtrack::environment {
namespace {

/// The primary templates are only declared: an alternative without a specialization below is an
/// incomplete type, which the static_asserts after the lists report.
template <class Spec>
struct CurrentRegistration;
template <class Spec>
struct DisturbanceRegistration;

constexpr std::string_view kEnvironmentDoc = "docs/environment.md";

// ---------------------------------------------------------------- currents

template <>
struct CurrentRegistration<NoCurrentParams> {
  static constexpr std::string_view kSummary = "still water (the default)";
  static constexpr std::string_view kDoc = kEnvironmentDoc;
  static constexpr bool kStochastic = false;
  static std::shared_ptr<const CurrentModel> Build(const NoCurrentParams& p) { return std::make_shared<NoCurrent>(p); }
  static bool MayBeNonZero(const NoCurrentParams&) { return false; }
  static std::vector<CurrentExample> Examples() { return {{"none", NoCurrentParams{}}}; }
};

template <>
struct CurrentRegistration<ConstantCurrentParams> {
  static constexpr std::string_view kSummary = "constant velocity in NED";
  static constexpr std::string_view kDoc = kEnvironmentDoc;
  static constexpr bool kStochastic = false;
  static std::shared_ptr<const CurrentModel> Build(const ConstantCurrentParams& p) {
    return std::make_shared<ConstantCurrent>(p);
  }
  static bool MayBeNonZero(const ConstantCurrentParams& p) { return !p.velocity.isZero(0.0); }
  static std::vector<CurrentExample> Examples() {
    ConstantCurrentParams p;  // scenarios/default.yaml
    p.velocity = Vector3(0.14, 0.14, 0.0);
    return {{"constant", p}};
  }
};

template <>
struct CurrentRegistration<TimeVaryingCurrentParams> {
  static constexpr std::string_view kSummary = "per NED component: mean + sum of sinusoids (exact derivative)";
  static constexpr std::string_view kDoc = kEnvironmentDoc;
  static constexpr bool kStochastic = false;
  static std::shared_ptr<const CurrentModel> Build(const TimeVaryingCurrentParams& p) {
    return std::make_shared<TimeVaryingCurrent>(p);
  }
  static bool MayBeNonZero(const TimeVaryingCurrentParams& p) {
    if (!p.mean.isZero(0.0)) return true;
    for (const auto* list : {&p.north, &p.east, &p.down}) {
      for (const auto& s : *list) {
        if (s.amplitude != 0.0) return true;
      }
    }
    return false;
  }
  static std::vector<CurrentExample> Examples() {
    TimeVaryingCurrentParams p;  // a tidal-like north current with a slower east swing
    p.mean = Vector3(0.1, 0.0, 0.0);
    p.north = {{0.2, 0.05, 0.0}, {0.05, 0.6, 1.0}};
    p.east = {{0.1, 0.01, 0.5}};
    p.down = {{0.01, 0.3, 0.0}};
    return {{"time_varying", p}};
  }
};

template <>
struct CurrentRegistration<GaussMarkovCurrentParams> {
  static constexpr std::string_view kSummary =
      "first-order Gauss-Markov speed and direction, clipped (Fossen 2021 §10.3)";
  static constexpr std::string_view kDoc = kEnvironmentDoc;
  static constexpr bool kStochastic = true;
  static std::shared_ptr<const CurrentModel> Build(const GaussMarkovCurrentParams& p) {
    return std::make_shared<GaussMarkovCurrent>(p);
  }
  static bool MayBeNonZero(const GaussMarkovCurrentParams& p) { return p.speed.mean != 0.0 || p.speed.sigma != 0.0; }
  static std::vector<CurrentExample> Examples() {
    GaussMarkovCurrentParams speed_only;  // tests/integration/cli_test.cpp's stochastic current
    speed_only.speed.mean = 0.1;
    speed_only.speed.mu = 0.5;
    speed_only.speed.sigma = 0.05;
    GaussMarkovCurrentParams clipped;  // speed and both directions vary; tight speed limits are hit
    clipped.speed = {0.3, 0.05, 0.2, 0.0, 0.5};
    clipped.alpha = {0.0, 0.1, 0.05, -0.2, 0.2};
    clipped.beta = {0.5, 0.1, 0.1, -3.0, 3.0};
    return {{"gauss_markov", speed_only}, {"gauss_markov_clipped", clipped}};
  }
};

// ---------------------------------------------------------------- disturbances

template <>
struct DisturbanceRegistration<DisturbanceTerm> {
  static constexpr std::string_view kSummary =
      "constant + amplitude sin(omega t + phase) on one DOF in [t_start, t_end) (the default without type:)";
  static constexpr std::string_view kDoc = kEnvironmentDoc;
  static constexpr bool kStochastic = false;
  static std::shared_ptr<const DisturbanceModel> Build(const DisturbanceTerm& p) {
    return std::make_shared<TermDisturbance>(p);
  }
  static std::vector<DisturbanceExample> Examples() {
    DisturbanceTerm surge;  // seed 003 Sec. 4: 20 + 10 sin(0.02 t) N
    surge.dof = Dof::kSurge;
    surge.constant = 20.0;
    surge.sine = {10.0, 0.02, 0.0};
    DisturbanceTerm pulse;  // a yaw moment pulse
    pulse.dof = Dof::kYaw;
    pulse.constant = 0.5;
    pulse.sine = {0.2, 1.0, 0.3};
    pulse.t_start = 1.0;
    pulse.t_end = 3.0;
    return {{"term", surge}, {"term_window", pulse}};
  }
};

template <>
struct DisturbanceRegistration<GaussMarkovDisturbanceParams> {
  static constexpr std::string_view kSummary =
      "first-order Gauss-Markov force on one DOF, exact discretisation, seeded (db/dt = -b/T + w)";
  static constexpr std::string_view kDoc = kEnvironmentDoc;
  static constexpr bool kStochastic = true;
  static std::shared_ptr<const DisturbanceModel> Build(const GaussMarkovDisturbanceParams& p) {
    return std::make_shared<GaussMarkovDisturbance>(p);
  }
  static std::vector<DisturbanceExample> Examples() {
    GaussMarkovDisturbanceParams sway;  // a slowly varying sway force
    sway.dof = Dof::kSway;
    sway.sigma = 5.0;
    sway.time_constant = 20.0;
    GaussMarkovDisturbanceParams gust;  // a fast heave gust in a window
    gust.dof = Dof::kHeave;
    gust.sigma = 2.0;
    gust.time_constant = 0.5;
    gust.t_start = 1.0;
    gust.t_end = 4.0;
    return {{"gauss_markov", sway}, {"gauss_markov_window", gust}};
  }
};

template <>
struct DisturbanceRegistration<WaveDisturbanceParams> {
  static constexpr std::string_view kSummary =
      "first-order wave excitation of a submerged spheroid in a long-crested JONSWAP sea, deep water, seeded phases";
  static constexpr std::string_view kDoc = kEnvironmentDoc;
  static constexpr bool kStochastic = true;
  static std::shared_ptr<const DisturbanceModel> Build(const WaveDisturbanceParams& p) {
    return std::make_shared<WaveDisturbance>(p);
  }
  static std::vector<DisturbanceExample> Examples() {
    WaveDisturbanceParams remus;  // a REMUS 100 hull (L 1.6 m, D 0.19 m, Fossen's PVS remus100.py) in a moderate sea
    remus.significant_height = 1.5;
    remus.peak_period = 7.0;
    remus.direction = 0.6;
    remus.length = 1.6;
    remus.diameter = 0.19;
    WaveDisturbanceParams swell;  // Pierson-Moskowitz swell, Froude-Krylov only, off-centre body, in a window
    swell.significant_height = 2.0;
    swell.peak_period = 12.0;
    swell.gamma = 1.0;
    swell.components = 25;
    swell.length = 3.0;
    swell.diameter = 0.4;
    swell.center = Vector3(0.1, 0.0, -0.02);
    swell.inertia_coefficient = 1.0;
    swell.t_start = 1.0;
    swell.t_end = 4.0;
    return {{"waves", remus}, {"waves_window", swell}};
  }
};

// ---------------------------------------------------------------- the checks over the lists

using CurrentTable = registry::RegistryTable<CurrentRegistration, CurrentSpec>;
static_assert(CurrentTable::kComplete,
              "a CurrentSpec alternative is not registered: add a CurrentRegistration<> for it in "
              "src/environment/registry.cpp");
using DisturbanceTable = registry::RegistryTable<DisturbanceRegistration, DisturbanceSpec>;
static_assert(DisturbanceTable::kComplete,
              "a DisturbanceSpec alternative is not registered: add a DisturbanceRegistration<> for it in "
              "src/environment/registry.cpp");

constexpr auto kCurrentInfos = CurrentTable::InfosWith<CurrentTypeInfo>(
    []<class T>(CurrentTypeInfo* info) { info->stochastic = CurrentRegistration<T>::kStochastic; });
constexpr auto kDisturbanceInfos = DisturbanceTable::InfosWith<DisturbanceTypeInfo>(
    []<class T>(DisturbanceTypeInfo* info) { info->stochastic = DisturbanceRegistration<T>::kStochastic; });

}  // namespace

std::span<const CurrentTypeInfo> CurrentTypes() { return kCurrentInfos; }
const CurrentTypeInfo& TypeInfoOf(const CurrentSpec& spec) { return CurrentTypes()[spec.index()]; }
const CurrentTypeInfo* FindCurrentType(std::string_view tag) { return FindComponentType(CurrentTypes(), tag); }

std::shared_ptr<const CurrentModel> BuildCurrent(const CurrentSpec& spec) {
  return std::visit(
      [](const auto& s) -> std::shared_ptr<const CurrentModel> {
        return CurrentRegistration<std::decay_t<decltype(s)>>::Build(s);
      },
      spec);
}

bool MayBeNonZero(const CurrentSpec& spec) {
  return std::visit([](const auto& s) { return CurrentRegistration<std::decay_t<decltype(s)>>::MayBeNonZero(s); },
                    spec);
}

std::vector<CurrentExample> CurrentExamples() { return CurrentTable::Examples<CurrentExample>(); }

std::span<const DisturbanceTypeInfo> DisturbanceTypes() { return kDisturbanceInfos; }
const DisturbanceTypeInfo& TypeInfoOf(const DisturbanceSpec& spec) { return DisturbanceTypes()[spec.index()]; }
const DisturbanceTypeInfo* FindDisturbanceType(std::string_view tag) {
  return FindComponentType(DisturbanceTypes(), tag);
}

std::shared_ptr<const DisturbanceModel> BuildDisturbance(const DisturbanceSpec& spec) {
  return std::visit(
      [](const auto& s) -> std::shared_ptr<const DisturbanceModel> {
        return DisturbanceRegistration<std::decay_t<decltype(s)>>::Build(s);
      },
      spec);
}

std::vector<DisturbanceExample> DisturbanceExamples() { return DisturbanceTable::Examples<DisturbanceExample>(); }

}  // namespace uvtrack::environment
