// The observer registry (registry.hpp): one Registration per ObserverSpec alternative.
//
// To add an observer type: its Params struct (kType + Serialize) and class deriving from
// DisturbanceObserver in a header of include/uvtrack/estimation/, the struct in the ObserverSpec
// list, and a Registration below (docs/observers.md "How to add an observer").
#include "uvtrack/estimation/registry.hpp"

#include "uvtrack/common/error.hpp"

namespace uvtrack::estimation {
namespace {

template <class Spec>
struct Registration;

template <>
struct Registration<NonlinearDisturbanceObserverParams> {
  static constexpr std::string_view kSummary =
      "nonlinear disturbance observer d_hat = z + L M nu on the nominal 6-DOF model (Chen et al. 2000)";
  static constexpr std::string_view kDoc = "docs/observers.md";
  static std::shared_ptr<const DisturbanceObserver> Build(const NonlinearDisturbanceObserverParams& p,
                                                          const ObserverBuildContext& ctx) {
    return std::make_shared<NonlinearDisturbanceObserver>(p, ctx.period, ctx.nominal);
  }
  static std::vector<ObserverExample> Examples() {
    NonlinearDisturbanceObserverParams p;
    p.gain = Vector6::Constant(2.0);
    NonlinearDisturbanceObserverParams partial;
    partial.gain << 1.0, 0.0, 5.0, 0.0, 0.0, 0.5;
    return {{"ndob_bluerov2", p, "bluerov2_heavy", 0.01}, {"ndob_remus100_partial", partial, "remus100", 0.02}};
  }
};

template <>
struct Registration<PrescribedTimeDisturbanceObserverParams> {
  static constexpr std::string_view kSummary =
      "prescribed-time disturbance observer d_hat = (K0 + C0 mu(t)) M nu + xi, error in its set from T on "
      "(Hong et al. 2024, Lemma 2)";
  static constexpr std::string_view kDoc = "docs/observers.md";
  static std::shared_ptr<const DisturbanceObserver> Build(const PrescribedTimeDisturbanceObserverParams& p,
                                                          const ObserverBuildContext& ctx) {
    return std::make_shared<PrescribedTimeDisturbanceObserver>(p, ctx.period, ctx.nominal);
  }
  static std::vector<ObserverExample> Examples() {
    const PrescribedTimeDisturbanceObserverParams table;  // Tables 1-3 of the paper
    PrescribedTimeDisturbanceObserverParams partial;      // the signed reading, roll and pitch off
    partial.k0 << 5.0, 5.0, 10.0, 0.0, 0.0, 2.0;
    partial.c0 << 1.0, 0.5, 2.0, 0.0, 0.0, 1.0;
    partial.prescribed_time = 1.0;
    partial.varpi = 0.5;
    partial.gain_reading = PtdoGainReading::kSigned;
    return {{"ptdo_bluerov2_table1", table, "bluerov2_heavy", 0.1},
            {"ptdo_bluerov2_table1_10ms", table, "bluerov2_heavy", 0.01},
            {"ptdo_remus100_signed_partial", partial, "remus100", 0.02}};
  }
};

using Table = registry::RegistryTable<Registration, ObserverSpec>;
static_assert(Table::kComplete,
              "an ObserverSpec alternative is not registered: add a Registration<> for it in src/estimation/registry.cpp");
constexpr auto kInfos = Table::Infos();

}  // namespace

std::span<const ComponentTypeInfo> ObserverTypes() { return kInfos; }

const ComponentTypeInfo& TypeInfoOf(const ObserverSpec& spec) { return ObserverTypes()[spec.index()]; }

const ComponentTypeInfo* FindObserverType(std::string_view tag) { return FindComponentType(ObserverTypes(), tag); }

std::shared_ptr<const DisturbanceObserver> BuildObserver(const ObserverSpec& spec, const ObserverBuildContext& ctx) {
  return std::visit(
      [&](const auto& s) -> std::shared_ptr<const DisturbanceObserver> {
        return Registration<std::decay_t<decltype(s)>>::Build(s, ctx);
      },
      spec);
}

std::shared_ptr<const DisturbanceObserver> BuildControllerObserver(const std::optional<ObserverSpec>& spec,
                                                                   const ObserverBuildContext& ctx) {
  if (!spec) return nullptr;
  try {
    return BuildObserver(*spec, ctx);
  } catch (const Error& e) {
    throw Error::ForKey(e.key().empty() ? "disturbance_observer" : "disturbance_observer." + e.key(), e.message());
  }
}

std::vector<ObserverExample> ObserverExamples() { return Table::Examples<ObserverExample>(); }

}  // namespace uvtrack::estimation
