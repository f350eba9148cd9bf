// Controller configs (tagged variant on `type`, stored inline in a controllers[] entry).
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "scenario/archive.hpp"
#include "scenario/nominal_fields.hpp"
#include "scenario/se3_controller_config.hpp"

namespace uvtrack::scenario {

struct PidConfig : NominalModelFields {
  using IsConfigStruct = void;
  static constexpr const char* kType = "pid";
  Vector6 kp = Vector6::Zero();
  Vector6 ki = Vector6::Zero();
  Vector6 kd = Vector6::Zero();
  std::optional<Vector6> integral_limit;
  bool conditional_integration = true;
  bool restoring_compensation = false;
  bool acceleration_feedforward = false;
  template <class A>
  void Serialize(A* a) {
    a->Visit("kp", &kp, kRequired);
    a->Visit("ki", &ki);
    a->Visit("kd", &kd);
    a->Visit("integral_limit", &integral_limit);
    a->Visit("conditional_integration", &conditional_integration);
    a->Visit("restoring_compensation", &restoring_compensation);
    a->Visit("acceleration_feedforward", &acceleration_feedforward);
    SerializeNominal(a);
  }
};

struct ComputedTorqueConfig : NominalModelFields {
  using IsConfigStruct = void;
  static constexpr const char* kType = "computed_torque";
  Vector6 kp = Vector6::Zero();
  Vector6 kd = Vector6::Zero();
  template <class A>
  void Serialize(A* a) {
    a->Visit("kp", &kp, kRequired);
    a->Visit("kd", &kd, kRequired);
    SerializeNominal(a);
  }
};

struct TorpedoAutopilotConfig {
  using IsConfigStruct = void;
  static constexpr const char* kType = "torpedo_autopilot";
  std::string speed_reference = "trajectory";  ///< trajectory | fixed
  double cruise_speed = 1.5;
  double along_track_gain = 0.0;
  double min_speed = 0.0;
  double max_speed = 2.5;
  double kp_u = 20.0;
  double ki_u = 5.0;
  std::optional<double> surge_integral_limit;
  double kp_z = 0.1;
  double ki_z = 0.001;
  std::optional<double> depth_integral_limit;
  double theta_max = 0.5235987755982988;
  bool pitch_feedforward = false;
  double kp_theta = 4.78;
  double kd_theta = 9.56;
  std::string heading_reference = "line_of_sight";  ///< line_of_sight | reference_yaw
  double lookahead = 20.0;
  double kp_psi = 4.77;
  double kd_psi = 9.54;
  bool yaw_rate_feedforward = true;
  template <class A>
  void Serialize(A* a) {
    a->Visit("speed_reference", &speed_reference);
    a->Visit("cruise_speed", &cruise_speed);
    a->Visit("along_track_gain", &along_track_gain);
    a->Visit("min_speed", &min_speed);
    a->Visit("max_speed", &max_speed);
    a->Visit("kp_u", &kp_u);
    a->Visit("ki_u", &ki_u);
    a->Visit("surge_integral_limit", &surge_integral_limit);
    a->Visit("kp_z", &kp_z);
    a->Visit("ki_z", &ki_z);
    a->Visit("depth_integral_limit", &depth_integral_limit);
    a->Visit("theta_max", &theta_max);
    a->Visit("pitch_feedforward", &pitch_feedforward);
    a->Visit("kp_theta", &kp_theta);
    a->Visit("kd_theta", &kd_theta);
    a->Visit("heading_reference", &heading_reference);
    a->Visit("lookahead", &lookahead);
    a->Visit("kp_psi", &kp_psi);
    a->Visit("kd_psi", &kd_psi);
    a->Visit("yaw_rate_feedforward", &yaw_rate_feedforward);
  }
};

/// Seed 003: virtual-velocity backstepping (eq. 10) + adaptive NTSMC (docs/controllers/seed3_ntsmc.md).
/// Defaults are the paper's Sec. 4 gains.
struct Seed3NtsmcConfig : NominalModelFields {
  using IsConfigStruct = void;
  static constexpr const char* kType = "seed3_ntsmc";
  Vector3 alpha = Vector3::Constant(0.5);
  Vector3 beta = Vector3::Constant(2.0);
  double theta_max = 1.4;
  Vector3 lambda = Vector3(0.5, 0.3, 0.3);
  Vector3 b = Vector3(1.0, 0.5, 0.5);
  Vector3 epsilon = Vector3(1.2, 0.8, 0.8);
  Vector3 xi = Vector3(0.1, 0.2, 0.2);
  bool use_sign = false;
  double u_min = 0.2;
  bool kinematic_coupling = true;
  double f_hat_max = 1e3;
  template <class A>
  void Serialize(A* a) {
    a->Visit("alpha", &alpha);
    a->Visit("beta", &beta);
    a->Visit("theta_max", &theta_max);
    a->Visit("lambda", &lambda);
    a->Visit("b", &b);
    a->Visit("epsilon", &epsilon);
    a->Visit("xi", &xi);
    a->Visit("use_sign", &use_sign);
    a->Visit("u_min", &u_min);
    a->Visit("kinematic_coupling", &kinematic_coupling);
    a->Visit("f_hat_max", &f_hat_max);
    SerializeNominal(a);
  }
};

/// Seed 004: adaptive backstepping with tanh-bounded virtual controls and parameter projection
/// (docs/controllers/seed4_backstepping.md). The extraction of the paper prints no gain values;
/// the defaults are this project's choice (documented there).
struct Seed4BacksteppingConfig : NominalModelFields {
  using IsConfigStruct = void;
  static constexpr const char* kType = "seed4_backstepping";
  double delta0 = 2.0;
  double delta1 = 0.5;
  double delta2 = 0.5;
  double c1 = 0.5;
  double c2 = 0.5;
  Vector3 rho = Vector3(2.0, 10.0, 10.0);
  Vector3 gamma = Vector3::Constant(0.5);
  double pitch_limit = 1.4;
  bool saturate = true;  ///< false: identity in place of every tanh (comparison only)
  /// Initial estimates = initial_fraction * the nominal model's parameter vector (paper: 30 %).
  double initial_fraction = 0.3;
  /// Projection box per parameter: [box_fraction_min, box_fraction_max] * nominal (ordered).
  double box_fraction_min = 0.1;
  double box_fraction_max = 3.0;
  /// Explicit per-parameter overrides (19 entries each, order of Seed4ParamNames()).
  std::optional<std::vector<double>> initial_estimates;
  std::optional<std::vector<double>> estimate_min;
  std::optional<std::vector<double>> estimate_max;
  template <class A>
  void Serialize(A* a) {
    a->Visit("delta0", &delta0);
    a->Visit("delta1", &delta1);
    a->Visit("delta2", &delta2);
    a->Visit("c1", &c1);
    a->Visit("c2", &c2);
    a->Visit("rho", &rho);
    a->Visit("gamma", &gamma);
    a->Visit("pitch_limit", &pitch_limit);
    a->Visit("saturate", &saturate);
    a->Visit("initial_fraction", &initial_fraction);
    a->Visit("box_fraction_min", &box_fraction_min);
    a->Visit("box_fraction_max", &box_fraction_max);
    a->Visit("initial_estimates", &initial_estimates);
    a->Visit("estimate_min", &estimate_min);
    a->Visit("estimate_max", &estimate_max);
    SerializeNominal(a);
  }
};

using ControllerConfig = std::variant<PidConfig, ComputedTorqueConfig, TorpedoAutopilotConfig, Seed3NtsmcConfig,
                                      Seed4BacksteppingConfig, Se3PdConfig, Se3MbcConfig, Se3AmbcConfig>;

}  // namespace uvtrack::scenario
