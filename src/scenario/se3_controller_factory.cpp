// Builders of the seed-000 exponential-coordinate controllers from their configs.
#include <cmath>

#include "scenario/factories.hpp"
#include "scenario/se3_controller_config.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/control/se3_adaptive.hpp"
#include "uvtrack/model/se3_rigid_body.hpp"

namespace uvtrack::scenario {

namespace {

control::Se3PdGains Gains(double kp, double kd) {
  control::Se3PdGains g;
  g.k_p = kp;
  g.k_d = kd;
  return g;
}

model::Se3RigidBodyParams NominalSe3(const model::VehicleParams& nominal, const SourceMap& map, const std::string& path) {
  try {
    return model::FromVehicleParams(nominal);
  } catch (const Error& e) {
    map.Fail(path, std::string("the nominal vehicle cannot be written in the form of seed 000 eq. (1): ") + e.what() +
                       " (use nominal_vehicle / nominal_overrides to give one that can)");
  }
}

void CheckNonNegative(const SourceMap& map, const std::string& path, const Eigen::VectorXd& v) {
  for (int i = 0; i < v.size(); ++i) {
    if (!(std::isfinite(v[i]) && v[i] >= 0.0)) map.Fail(path, "adaptation gains must be finite and >= 0 (0 holds a parameter)");
  }
}

}  // namespace

std::shared_ptr<const control::Controller> BuildSe3Pd(const Se3PdConfig& c, const control::ControlContext& ctx) {
  return std::make_shared<control::Se3PdController>(Gains(c.kp, c.kd), ctx);
}

std::shared_ptr<const control::Controller> BuildSe3Mbc(const Se3MbcConfig& c, const control::ControlContext& ctx,
                                                       const model::VehicleParams& nominal, const SourceMap& map,
                                                       const std::string& path) {
  return std::make_shared<control::Se3ModelBasedController>(Gains(c.kp, c.kd), ctx, NominalSe3(nominal, map, path));
}

std::shared_ptr<const control::Controller> BuildSe3Ambc(const Se3AmbcConfig& c, const control::ControlContext& ctx,
                                                        const model::VehicleParams& nominal, const SourceMap& map,
                                                        const std::string& path) {
  control::Se3AdaptiveParams p;
  p.gains = Gains(c.kp, c.kd);
  if (!(std::isfinite(c.epsilon) && c.epsilon > 0.0)) {
    map.Fail(path + ".epsilon", "epsilon must be > 0 (the weight of dpsi in the update law (10)); the paper gives no "
                                "value, Theorem 2.1 bounds it (docs/controllers/se3_adaptive.md)");
  }
  p.epsilon = c.epsilon;
  if (c.model == "uncoupled16") {
    p.model = model::Se3ParamModel::kUncoupled16;
  } else if (c.model == "coupled241") {
    p.model = model::Se3ParamModel::kCoupled241;
  } else {
    map.Fail(path + ".model", "unknown model '" + c.model + "'; use uncoupled16 or coupled241");
  }
  if (c.regressor_pose == "actual") {
    p.regressor_pose = control::Se3RegressorPose::kActual;
  } else if (c.regressor_pose == "desired") {
    p.regressor_pose = control::Se3RegressorPose::kDesired;
  } else {
    map.Fail(path + ".regressor_pose", "unknown value '" + c.regressor_pose + "'; use actual or desired");
  }

  // Initial estimates: the nominal model or zero, then the uncoupled overrides.
  model::Se3RigidBodyParams init;
  if (c.initial.from == "nominal") {
    init = NominalSe3(nominal, map, path + ".initial.from");
  } else if (c.initial.from == "zero") {
    init.M.setZero();
    for (auto& D : init.D) D.setZero();
    init.g = 0.0;
    init.b.setZero();
  } else {
    map.Fail(path + ".initial.from", "unknown value '" + c.initial.from + "'; use nominal or zero");
  }
  for (int i = 0; i < 6; ++i) {
    if (c.initial.m) init.M(i, i) = (*c.initial.m)[i];
    if (c.initial.d) init.D[i](i, i) = (*c.initial.d)[i];
  }
  if (c.initial.g) init.g = *c.initial.g;
  if (c.initial.b) init.b = *c.initial.b;

  const auto& gm = c.gains.m;
  const auto& gd = c.gains.d;
  if (p.model == model::Se3ParamModel::kUncoupled16) {
    p.theta0 = model::ToTheta16(init);
    p.gain_diag = control::Se3Gains16(gm, gd, c.gains.g, c.gains.b);
  } else {
    p.theta0 = model::ToTheta241(init);
    p.gain_diag = Eigen::VectorXd::Zero(model::kTheta241Size);
    for (int j = 0; j < 6; ++j) {
      for (int k = j; k < 6; ++k) p.gain_diag[model::Theta241Mass(j, k)] = std::sqrt(std::max(0.0, gm[j] * gm[k]));
      for (int i = 0; i < 6; ++i) {
        for (int k = 0; k < 6; ++k) p.gain_diag[model::Theta241Drag(i, j, k)] = gd[j];
      }
    }
    p.gain_diag[model::kTheta241G] = c.gains.g;
    for (int l = 0; l < 3; ++l) p.gain_diag[model::Theta241B(l)] = c.gains.b[l];
  }
  CheckNonNegative(map, path + ".gains", p.gain_diag);
  return std::make_shared<control::Se3AdaptiveController>(std::move(p), ctx);
}

}  // namespace uvtrack::scenario
