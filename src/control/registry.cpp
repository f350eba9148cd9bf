// The controller registry (registry.hpp): one Registration per ControllerSpec alternative.
//
// To add a controller type: its Params struct (kType + Serialize) and class in a header of this
// folder, the struct in the ControllerSpec list, and a Registration below. docs/design.md
// "How to add a controller" walks through it.
#include "uvtrack/control/registry.hpp"

#include <array>
#include <numbers>
#include <type_traits>

#include "uvtrack/common/error.hpp"
#include "uvtrack/model/five_dof_model.hpp"
#include "uvtrack/model/se3_rigid_body.hpp"

namespace uvtrack::control {
namespace {

/// The primary template is only declared: a ControllerSpec alternative without a specialization
/// below is an incomplete type, which the static_assert after the list reports.
template <class Spec>
struct Registration;

const model::VehicleParams& RequireNominal(const ControllerBuildContext& ctx, std::string_view tag) {
  if (!ctx.nominal) throw Error(std::string(tag) + ": needs a nominal vehicle model");
  return *ctx.nominal;
}

model::Se3RigidBodyParams NominalInSe3Form(const model::VehicleParams& nominal) {
  try {
    return model::FromVehicleParams(nominal);
  } catch (const Error& e) {
    throw Error(std::string("the nominal vehicle cannot be written in the form of seed 000 eq. (1): ") + e.what() +
                " (use nominal_vehicle / nominal_overrides to give one that can)");
  }
}

constexpr DofMask kSurgePitchYaw = model::kFiveDofInputs;

// ---------------------------------------------------------------- the registrations

template <>
struct Registration<PidParams> {
  static constexpr std::string_view kSummary =
      "fully actuated body-frame PID with anti-windup, optional restoring compensation and feed-forward";
  static constexpr std::string_view kDoc = "docs/controllers/pid.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const PidParams& p, const ControllerBuildContext& ctx) {
    std::optional<model::VehicleParams> nominal;
    if (p.restoring_compensation || p.acceleration_feedforward) nominal = ctx.nominal;
    return std::make_shared<PidController>(p, ctx.control, nominal);
  }
  static std::vector<ControllerExample> Examples() {
    PidParams p;  // the gains of scenarios/default.yaml
    p.kp << 60, 60, 60, 20, 20, 20;
    p.ki << 6, 6, 6, 2, 2, 2;
    p.kd << 80, 80, 80, 8, 8, 8;
    p.integral_limit << 2, 2, 2, 1, 1, 1;
    p.restoring_compensation = true;
    PidParams plain = p;
    plain.restoring_compensation = false;
    PidParams ff = p;
    ff.acceleration_feedforward = true;
    return {{"pid", p, "bluerov2_heavy"},
            {"pid_no_compensation_4dof", plain, "bluerov2_heavy", DofMask{0b100111u}},
            {"pid_feedforward", ff, "bluerov2_heavy"}};
  }
};

template <>
struct Registration<ComputedTorqueParams> {
  static constexpr std::string_view kSummary =
      "feedback linearization / computed torque with its own nominal model, optionally a disturbance observer";
  static constexpr std::string_view kDoc = "docs/controllers/computed_torque.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const ComputedTorqueParams& p, const ControllerBuildContext& ctx) {
    return std::make_shared<ComputedTorqueController>(p, ctx.control, RequireNominal(ctx, p.kType));
  }
  static std::vector<ControllerExample> Examples() {
    ComputedTorqueParams p;  // the gains of scenarios/default.yaml
    p.kp << 1.0, 1.0, 1.0, 4.0, 4.0, 4.0;
    p.kd << 2.0, 2.0, 2.0, 4.0, 4.0, 4.0;
    ComputedTorqueParams auv;
    auv.kp = Vector6::Constant(4.0);
    auv.kd = Vector6::Constant(4.0);
    ComputedTorqueParams dob = p;
    estimation::NonlinearDisturbanceObserverParams ndob;
    ndob.gain = Vector6::Constant(2.0);
    dob.disturbance_observer = ndob;
    return {{"computed_torque", p, "bluerov2_heavy"},
            {"computed_torque_auv_3dof", auv, "remus100", kSurgePitchYaw},
            {"computed_torque_ndob", dob, "bluerov2_heavy"}};
  }
};

template <>
struct Registration<TorpedoAutopilotParams> {
  static constexpr std::string_view kSummary =
      "underactuated AUV: surge-speed PI, depth via pitch, heading via yaw (LOS)";
  static constexpr std::string_view kDoc = "docs/controllers/torpedo_autopilot.md";
  static constexpr bool kUsesNominal = false;
  static std::shared_ptr<const Controller> Build(const TorpedoAutopilotParams& p, const ControllerBuildContext& ctx) {
    return std::make_shared<TorpedoAutopilot>(p, ctx.control);
  }
  static std::vector<ControllerExample> Examples() {
    TorpedoAutopilotParams los;
    los.lookahead = 10.0;
    los.along_track_gain = 0.1;
    TorpedoAutopilotParams fixed;
    fixed.speed_reference = SpeedReference::kFixed;
    fixed.heading_reference = HeadingReference::kReferenceYaw;
    fixed.along_track_gain = 0.2;
    fixed.pitch_feedforward = true;
    fixed.surge_integral_limit = 10.0;
    fixed.depth_integral_limit = 0.2;
    return {{"torpedo_autopilot", los, "remus100", kSurgePitchYaw},
            {"torpedo_autopilot_fixed_speed", fixed, "remus100", kSurgePitchYaw}};
  }
};

template <>
struct Registration<NtsmcBacksteppingParams> {
  static constexpr std::string_view kSummary =
      "virtual-velocity backstepping (eq. 10) + adaptive non-singular terminal SMC, underactuated 5-DOF AUV "
      "(Jiang, Guo, Yu 2018)";
  static constexpr std::string_view kDoc = "docs/controllers/ntsmc_backstepping.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const NtsmcBacksteppingParams& p, const ControllerBuildContext& ctx) {
    return MakeNtsmcBackstepping(p, ctx.control, RequireNominal(ctx, p.kType));
  }
  static std::vector<ControllerExample> Examples() {
    return {{"ntsmc_backstepping", NtsmcBacksteppingParams{}, "seed3_auv", kSurgePitchYaw, 0.01}};
  }
};

template <>
struct Registration<SaturatedAdaptiveBacksteppingSpec> {
  static constexpr std::string_view kSummary =
      "adaptive backstepping with tanh-bounded virtual controls and projected estimates, underactuated 5-DOF AUV "
      "(Rezazadegan, Shojaei 2013)";
  static constexpr std::string_view kDoc = "docs/controllers/saturated_adaptive_backstepping.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const SaturatedAdaptiveBacksteppingSpec& s, const ControllerBuildContext& ctx) {
    SaturatedAdaptiveBacksteppingParams p = s.gains;
    s.estimates.Apply(BacksteppingThetaOf(RequireNominal(ctx, s.kType)), &p);
    return std::make_shared<SaturatedAdaptiveBackstepping>(p, ctx.control);
  }
  static std::vector<ControllerExample> Examples() {
    SaturatedAdaptiveBacksteppingSpec plain;
    plain.gains.saturate = false;
    return {{"saturated_adaptive_backstepping", SaturatedAdaptiveBacksteppingSpec{}, "seed4_auv", kSurgePitchYaw, 0.01},
            {"adaptive_backstepping_unsaturated", plain, "seed4_auv", kSurgePitchYaw, 0.01}};
  }
};

template <>
struct Registration<Se3PdParams> {
  static constexpr std::string_view kSummary = "PD control in exponential coordinates on SE(3) (PDC; seed 000)";
  static constexpr std::string_view kDoc = "docs/controllers/se3_adaptive.md";
  static constexpr bool kUsesNominal = false;
  static std::shared_ptr<const Controller> Build(const Se3PdParams& p, const ControllerBuildContext& ctx) {
    return std::make_shared<Se3PdController>(p.gains, ctx.control);
  }
  static std::vector<ControllerExample> Examples() { return {{"se3_pd", Se3PdParams{}, "jhu_rov", DofMask::All(), 0.01}}; }
};

template <>
struct Registration<Se3MbcParams> {
  static constexpr std::string_view kSummary =
      "model-based control on SE(3) with known parameters (Theorem 1.1, eq. 6; seed 000)";
  static constexpr std::string_view kDoc = "docs/controllers/se3_adaptive.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const Se3MbcParams& p, const ControllerBuildContext& ctx) {
    return std::make_shared<Se3ModelBasedController>(p.gains, ctx.control,
                                                     NominalInSe3Form(RequireNominal(ctx, p.kType)));
  }
  static std::vector<ControllerExample> Examples() {
    return {{"se3_mbc", Se3MbcParams{}, "jhu_rov", DofMask::All(), 0.01}};
  }
};

template <>
struct Registration<Se3AmbcSpec> {
  static constexpr std::string_view kSummary =
      "adaptive model-based control on SE(3), 16 or 241 parameters (Theorem 2.1, eqs. 9-10; seed 000)";
  static constexpr std::string_view kDoc = "docs/controllers/se3_adaptive.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const Se3AmbcSpec& s, const ControllerBuildContext& ctx) {
    std::optional<model::Se3RigidBodyParams> nominal;
    if (s.initial.from == Se3InitialFrom::kNominal) {
      try {
        nominal = NominalInSe3Form(RequireNominal(ctx, s.kType));
      } catch (const Error& e) {
        throw Error::ForKey("initial.from", e.message());
      }
    }
    return std::make_shared<Se3AdaptiveController>(s.Resolve(nominal ? &*nominal : nullptr), ctx.control);
  }
  static std::vector<ControllerExample> Examples() {
    Se3AmbcSpec s;  // the paper's §III-D gains, eps of scenarios/studies/jhu-ambc
    s.params.epsilon = 0.05;
    s.gains.m = Vector6::Constant(1000.0);
    s.gains.d = Vector6::Constant(5000.0);
    s.gains.g = 0.5;
    s.gains.b = Vector3(0.5, 0.5, 10.0);
    Se3AmbcSpec coupled = s;
    coupled.params.model = model::Se3ParamModel::kCoupled241;
    return {{"se3_ambc16", s, "jhu_rov", DofMask::All(), 0.01}, {"se3_ambc241", coupled, "jhu_rov", DofMask::All(), 0.01}};
  }
};

template <>
struct Registration<OpenLoopParams> {
  static constexpr std::string_view kSummary =
      "open-loop schedule of generalized forces (constant, steps, ramps, sinusoids; empty = no control)";
  static constexpr std::string_view kDoc = "docs/controllers/open_loop.md";
  static constexpr bool kUsesNominal = false;
  static std::shared_ptr<const Controller> Build(const OpenLoopParams& p, const ControllerBuildContext& ctx) {
    return std::make_shared<OpenLoopController>(p, ctx.control);
  }
  static std::vector<ControllerExample> Examples() {
    OpenLoopParams p;
    ForceTerm surge;
    surge.dof = Dof::kSurge;
    surge.value = 20.0;
    surge.t_start = 0.1;
    ForceTerm yaw;
    yaw.dof = Dof::kYaw;
    yaw.shape = ForceShape::kRamp;
    yaw.value = 2.0;
    yaw.ramp_time = 1.0;
    ForceTerm heave;
    heave.dof = Dof::kHeave;
    heave.shape = ForceShape::kSine;
    heave.value = 5.0;
    heave.omega = 0.5;
    heave.t_end = 100.0;
    p.terms = {surge, yaw, heave};
    return {{"open_loop", p, "bluerov2_heavy"}};
  }
};

template <>
struct Registration<StateTransformMpcParams> {
  static constexpr std::string_view kSummary =
      "state-transform MPC guidance (3-DOF diving / 5-DOF searching, dense QP) + sliding-mode velocity loop "
      "with an optional disturbance observer (Hong et al. 2024)";
  static constexpr std::string_view kDoc = "docs/controllers/state_transform_mpc.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const StateTransformMpcParams& p, const ControllerBuildContext& ctx) {
    return MakeStateTransformMpc(p, ctx.control, RequireNominal(ctx, p.kType));
  }
  static std::vector<ControllerExample> Examples() {
    constexpr DofMask kFiveDof{0b110111u};  // u, v, w, q, r: the paper's generalized forces
    StateTransformMpcParams paper;  // Tables 1-3, diving to 5 m
    paper.guidance.target_depth = 5.0;
    StateTransformMpcParams mpc_smc = paper;  // the paper's "MPC-SMC" baseline
    mpc_smc.guidance.transform = false;
    StateTransformMpcParams with_observer = paper;
    with_observer.velocity.disturbance_observer = estimation::PrescribedTimeDisturbanceObserverParams{};
    return {{"state_transform_mpc", paper, "remus100_prestero", kFiveDof, 0.02},
            {"mpc_smc_five_dof", mpc_smc, "remus100_prestero", kFiveDof, 0.02},
            {"state_transform_mpc_ptdo", with_observer, "remus100_prestero", kFiveDof, 0.02}};
  }
};

// Seed 002 (Tabatabaee-Nasab, Moosavian 2024): outer PID (eq. 16) + FLC / SMC / ATSMC inner loops.
// The paper's forces are in x, y, z; the examples run on the fully actuated BlueROV2 Heavy and
// on REMUS 100 (whose default actuation commands only surge of the three).
template <class P>
std::vector<ControllerExample> InnerOuterExamples(const char* name, const P& p) {
  return {{name, p, "bluerov2_heavy", DofMask::All(), 0.02},
          {std::string(name) + "_remus100", p, "remus100", DofMask::All(), 0.02}};
}

template <>
struct Registration<InnerOuterFlcParams> {
  static constexpr std::string_view kSummary =
      "outer position PID (eq. 16) + feedback-linearizing velocity loop (eq. 18), forces in x, y, z "
      "(Tabatabaee-Nasab, Moosavian 2024)";
  static constexpr std::string_view kDoc = "docs/controllers/inner_outer.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const InnerOuterFlcParams& p, const ControllerBuildContext& ctx) {
    return MakeInnerOuter(p, ctx.control, RequireNominal(ctx, p.kType));
  }
  static std::vector<ControllerExample> Examples() { return InnerOuterExamples("io_flc", InnerOuterFlcParams{}); }
};

template <>
struct Registration<InnerOuterSmcParams> {
  static constexpr std::string_view kSummary =
      "outer position PID (eq. 16) + integral sliding-mode velocity loop (eqs. 23-24), forces in x, y, z "
      "(Tabatabaee-Nasab, Moosavian 2024)";
  static constexpr std::string_view kDoc = "docs/controllers/inner_outer.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const InnerOuterSmcParams& p, const ControllerBuildContext& ctx) {
    return MakeInnerOuter(p, ctx.control, RequireNominal(ctx, p.kType));
  }
  static std::vector<ControllerExample> Examples() {
    InnerOuterSmcParams tanh;
    tanh.inner.switching = SwitchingKind::kTanh;
    tanh.inner.scale_by_inertia = true;
    auto v = InnerOuterExamples("io_smc", InnerOuterSmcParams{});
    v.push_back({"io_smc_tanh_scaled", tanh, "bluerov2_heavy", DofMask::All(), 0.02});
    return v;
  }
};

template <>
struct Registration<InnerOuterAtsmcParams> {
  static constexpr std::string_view kSummary =
      "outer position PID (eq. 16) + adaptive integral terminal sliding-mode velocity loop (eqs. 28-32), "
      "forces in x, y, z (Tabatabaee-Nasab, Moosavian 2024)";
  static constexpr std::string_view kDoc = "docs/controllers/inner_outer.md";
  static constexpr bool kUsesNominal = true;
  static std::shared_ptr<const Controller> Build(const InnerOuterAtsmcParams& p, const ControllerBuildContext& ctx) {
    return MakeInnerOuter(p, ctx.control, RequireNominal(ctx, p.kType));
  }
  static std::vector<ControllerExample> Examples() {
    InnerOuterAtsmcParams singular;
    singular.inner.singular_term = true;
    singular.inner.switching = SwitchingKind::kSat;
    auto v = InnerOuterExamples("io_atsmc", InnerOuterAtsmcParams{});
    v.push_back({"io_atsmc_singular_term", singular, "bluerov2_heavy", DofMask::All(), 0.02});
    return v;
  }
};

template <>
struct Registration<ZigZagParams> {
  static constexpr std::string_view kSummary =
      "zig-zag manoeuvre: a yaw (or pitch) moment reversed each time the heading (or pitch) deviation "
      "reaches the switch angle, with a constant surge force";
  static constexpr std::string_view kDoc = "docs/controllers/zigzag.md";
  static constexpr bool kUsesNominal = false;
  static std::shared_ptr<const Controller> Build(const ZigZagParams& p, const ControllerBuildContext& ctx) {
    return std::make_shared<ZigZagController>(p, ctx.control);
  }
  static std::vector<ControllerExample> Examples() {
    ZigZagParams horizontal;  // full rudder (beyond the 4.466 N m limit), 20 deg switch, full thrust
    horizontal.command = 10.0;
    horizontal.switch_angle = 20.0 * std::numbers::pi / 180.0;
    horizontal.t_start = 0.5;
    horizontal.surge_force = 41.2;
    ZigZagParams vertical = horizontal;
    vertical.dof = Dof::kPitch;
    vertical.switch_angle = 10.0 * std::numbers::pi / 180.0;
    return {{"zigzag_horizontal", horizontal, "remus100", DofMask::All(), 0.02},
            {"zigzag_vertical", vertical, "remus100", DofMask::All(), 0.02}};
  }
};

// ---------------------------------------------------------------- the checks over the list

using Table = registry::RegistryTable<Registration, ControllerSpec>;
static_assert(Table::kComplete,
              "a ControllerSpec alternative is not registered: add a Registration<> for it in src/control/registry.cpp");

constexpr auto kInfos = Table::InfosWith<ControllerTypeInfo>(
    []<class T>(ControllerTypeInfo* info) { info->uses_nominal = Registration<T>::kUsesNominal; });

}  // namespace

std::span<const ControllerTypeInfo> ControllerTypes() { return kInfos; }

const ControllerTypeInfo& TypeInfoOf(const ControllerSpec& spec) { return ControllerTypes()[spec.index()]; }

const ControllerTypeInfo* FindControllerType(std::string_view tag) { return FindComponentType(ControllerTypes(), tag); }

std::shared_ptr<const Controller> BuildController(const ControllerSpec& spec, const ControllerBuildContext& ctx) {
  return std::visit(
      [&](const auto& s) -> std::shared_ptr<const Controller> {
        return Registration<std::decay_t<decltype(s)>>::Build(s, ctx);
      },
      spec);
}

std::vector<ControllerExample> ControllerExamples() { return Table::Examples<ControllerExample>(); }

}  // namespace uvtrack::control
