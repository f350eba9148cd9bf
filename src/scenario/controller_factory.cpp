#include "scenario/factories.hpp"
#include "uvtrack/control/computed_torque.hpp"
#include "uvtrack/control/pid.hpp"
#include "uvtrack/control/seed3_ntsmc.hpp"
#include "uvtrack/control/seed4_backstepping.hpp"
#include "uvtrack/control/torpedo_autopilot.hpp"

namespace uvtrack::scenario {

namespace {

model::VehicleParams Nominal(const NominalModelFields& f, const ControllerBuildContext& ctx, const std::string& path) {
  const bool has_overrides = f.nominal_overrides.IsDefined() && !f.nominal_overrides.IsNull();
  if (!f.nominal_vehicle && !has_overrides) return ctx.nominal;
  return ctx.load_nominal(f.nominal_vehicle.value_or(""), f.nominal_overrides, path);
}

}  // namespace

std::shared_ptr<const control::Controller> BuildController(const ControllerConfig& c, const ControllerBuildContext& ctx,
                                                           const SourceMap& map, const std::string& path) {
  try {
    if (const auto* p = std::get_if<PidConfig>(&c)) {
      control::PidParams pp;
      pp.kp = p->kp;
      pp.ki = p->ki;
      pp.kd = p->kd;
      if (p->integral_limit) pp.integral_limit = *p->integral_limit;
      pp.conditional_integration = p->conditional_integration;
      pp.restoring_compensation = p->restoring_compensation;
      pp.acceleration_feedforward = p->acceleration_feedforward;
      std::optional<model::VehicleParams> nominal;
      if (pp.restoring_compensation || pp.acceleration_feedforward) nominal = Nominal(*p, ctx, path);
      return std::make_shared<control::PidController>(pp, ctx.control, nominal);
    }
    if (const auto* ct = std::get_if<ComputedTorqueConfig>(&c)) {
      control::ComputedTorqueParams cp;
      cp.kp = ct->kp;
      cp.kd = ct->kd;
      return std::make_shared<control::ComputedTorqueController>(cp, ctx.control, Nominal(*ct, ctx, path));
    }
    if (const auto* s3 = std::get_if<Seed3NtsmcConfig>(&c)) {
      control::Seed3ControllerParams sp;
      sp.kinematic.alpha = s3->alpha;
      sp.kinematic.beta = s3->beta;
      sp.kinematic.theta_max = s3->theta_max;
      sp.ntsmc.lambda = s3->lambda;
      sp.ntsmc.b = s3->b;
      sp.ntsmc.epsilon = s3->epsilon;
      sp.ntsmc.xi = s3->xi;
      sp.ntsmc.use_sign = s3->use_sign;
      sp.ntsmc.u_min = s3->u_min;
      sp.ntsmc.kinematic_coupling = s3->kinematic_coupling;
      sp.ntsmc.f_hat_max = s3->f_hat_max;
      return control::MakeSeed3Controller(sp, ctx.control, Nominal(*s3, ctx, path));
    }
    if (const auto* e = std::get_if<Se3PdConfig>(&c)) return BuildSe3Pd(*e, ctx.control);
    if (const auto* e = std::get_if<Se3MbcConfig>(&c)) return BuildSe3Mbc(*e, ctx.control, Nominal(*e, ctx, path), map, path);
    if (const auto* e = std::get_if<Se3AmbcConfig>(&c)) return BuildSe3Ambc(*e, ctx.control, Nominal(*e, ctx, path), map, path);
    if (const auto* s4 = std::get_if<Seed4BacksteppingConfig>(&c)) {
      control::Seed4BacksteppingParams sp;
      sp.delta0 = s4->delta0;
      sp.delta1 = s4->delta1;
      sp.delta2 = s4->delta2;
      sp.c1 = s4->c1;
      sp.c2 = s4->c2;
      sp.rho = s4->rho;
      sp.gamma = s4->gamma;
      sp.pitch_limit = s4->pitch_limit;
      sp.saturate = s4->saturate;
      const control::Seed4ParamVector nominal = control::Seed4ParamsOf(Nominal(*s4, ctx, path));
      control::SetSeed4EstimatesFromNominal(nominal, s4->initial_fraction, s4->box_fraction_min,
                                            s4->box_fraction_max, &sp);
      auto override_with = [&](const std::optional<std::vector<double>>& v, const char* key,
                               control::Seed4ParamVector* dst) {
        if (!v) return;
        if (v->size() != static_cast<std::size_t>(control::kSeed4NumParams)) {
          map.Fail(path + "." + key, "expected " + std::to_string(control::kSeed4NumParams) +
                                         " values (theta_u, theta_q, theta_r; docs/controllers/seed4_backstepping.md)");
        }
        for (int i = 0; i < control::kSeed4NumParams; ++i) (*dst)[i] = (*v)[i];
      };
      override_with(s4->initial_estimates, "initial_estimates", &sp.initial);
      override_with(s4->estimate_min, "estimate_min", &sp.theta_min);
      override_with(s4->estimate_max, "estimate_max", &sp.theta_max);
      return std::make_shared<control::Seed4Backstepping>(sp, ctx.control);
    }
    const auto& t = std::get<TorpedoAutopilotConfig>(c);
    control::TorpedoAutopilotParams tp;
    if (t.speed_reference == "trajectory") {
      tp.speed_reference = control::SpeedReference::kTrajectory;
    } else if (t.speed_reference == "fixed") {
      tp.speed_reference = control::SpeedReference::kFixed;
    } else {
      map.Fail(path + ".speed_reference", "unknown value '" + t.speed_reference + "'; use trajectory or fixed");
    }
    if (t.heading_reference == "line_of_sight") {
      tp.heading_reference = control::HeadingReference::kLineOfSight;
    } else if (t.heading_reference == "reference_yaw") {
      tp.heading_reference = control::HeadingReference::kReferenceYaw;
    } else {
      map.Fail(path + ".heading_reference",
               "unknown value '" + t.heading_reference + "'; use line_of_sight or reference_yaw");
    }
    tp.cruise_speed = t.cruise_speed;
    tp.along_track_gain = t.along_track_gain;
    tp.min_speed = t.min_speed;
    tp.max_speed = t.max_speed;
    tp.kp_u = t.kp_u;
    tp.ki_u = t.ki_u;
    if (t.surge_integral_limit) tp.surge_integral_limit = *t.surge_integral_limit;
    tp.kp_z = t.kp_z;
    tp.ki_z = t.ki_z;
    if (t.depth_integral_limit) tp.depth_integral_limit = *t.depth_integral_limit;
    tp.theta_max = t.theta_max;
    tp.pitch_feedforward = t.pitch_feedforward;
    tp.kp_theta = t.kp_theta;
    tp.kd_theta = t.kd_theta;
    tp.lookahead = t.lookahead;
    tp.kp_psi = t.kp_psi;
    tp.kd_psi = t.kd_psi;
    tp.yaw_rate_feedforward = t.yaw_rate_feedforward;
    return std::make_shared<control::TorpedoAutopilot>(tp, ctx.control);
  } catch (const Error& e) {
    const std::string msg = e.what();
    if (msg.rfind(map.Find(path).file, 0) == 0 && !map.Find(path).file.empty()) throw;  // already located
    map.Fail(path, msg);
  }
}

std::vector<std::pair<std::string, std::string>> ControllerTypes() {
  return {
      {"pid", "fully actuated body-frame PID with anti-windup, optional restoring compensation and feed-forward"},
      {"computed_torque", "feedback linearization / computed torque with its own nominal model"},
      {"torpedo_autopilot", "underactuated AUV: surge-speed PI, depth via pitch, heading via yaw (LOS)"},
      {"seed3_ntsmc", "seed 003: virtual-velocity backstepping (eq. 10) + adaptive non-singular terminal SMC"},
      {"seed4_backstepping",
       "seed 004: adaptive backstepping, tanh-bounded virtual controls, projected parameter estimates (surge/pitch/yaw)"},
      {"se3_pd", "seed 000: PD control in exponential coordinates on SE(3) (PDC)"},
      {"se3_mbc", "seed 000: model-based control on SE(3) with known parameters (Theorem 1.1, eq. 6)"},
      {"se3_ambc", "seed 000: adaptive model-based control on SE(3), 16 or 241 parameters (Theorem 2.1, eqs. 9-10)"},
  };
}

}  // namespace uvtrack::scenario
