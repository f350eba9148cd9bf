// Configs of the seed-000 exponential-coordinate controllers (docs/controllers/se3_adaptive.md,
// docs/scenario_format.md "se3_pd, se3_mbc, se3_ambc"). Part of the ControllerConfig variant.
#pragma once

#include <optional>
#include <string>

#include "scenario/archive.hpp"
#include "scenario/nominal_fields.hpp"

namespace uvtrack::scenario {

/// Per-parameter adaptation gains of §III (diagonal K_theta). A gain of 0 holds the parameter at
/// its initial value ("known parameter", §II-C). For the coupled model, entry M_jk gets
/// sqrt(m_j m_k) and every entry of row j of each D_i gets d_j.
struct Se3GainsConfig {
  using IsConfigStruct = void;
  Vector6 m = Vector6::Zero();  ///< gamma_m1..6
  Vector6 d = Vector6::Zero();  ///< gamma_d1..6
  double g = 0.0;               ///< gamma_g
  Vector3 b = Vector3::Zero();  ///< gamma_b1..3
  template <class A>
  void Serialize(A* a) {
    a->Visit("m", &m);
    a->Visit("d", &d);
    a->Visit("g", &g);
    a->Visit("b", &b);
  }
};

/// Initial estimates theta_hat(t0): from the nominal model or zero, then optional overrides of
/// the uncoupled entries (paper signs: drags d_i < 0, g = W - B, b = W r_g - B r_b).
struct Se3InitialConfig {
  using IsConfigStruct = void;
  std::string from = "nominal";  ///< nominal | zero
  std::optional<Vector6> m;      ///< m1..m6 (diagonal of M)
  std::optional<Vector6> d;      ///< d1..d6 (diagonal drags)
  std::optional<double> g;
  std::optional<Vector3> b;
  template <class A>
  void Serialize(A* a) {
    a->Visit("from", &from);
    a->Visit("m", &m);
    a->Visit("d", &d);
    a->Visit("g", &g);
    a->Visit("b", &b);
  }
};

/// Exponential-coordinate PD control (PDC of §III): u = -(k_p A^-T(dpsi) dpsi + k_d dv).
struct Se3PdConfig {
  using IsConfigStruct = void;
  static constexpr const char* kType = "se3_pd";
  double kp = 300.0;
  double kd = 100.0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("kp", &kp);
    a->Visit("kd", &kd);
  }
};

/// Model-based control, Theorem 1.1, eq. (6), with the nominal model as known parameters.
struct Se3MbcConfig : NominalModelFields {
  using IsConfigStruct = void;
  static constexpr const char* kType = "se3_mbc";
  double kp = 300.0;
  double kd = 100.0;
  template <class A>
  void Serialize(A* a) {
    a->Visit("kp", &kp);
    a->Visit("kd", &kd);
    SerializeNominal(a);
  }
};

/// Adaptive model-based control, Theorem 2.1, eqs. (9)-(10).
struct Se3AmbcConfig : NominalModelFields {
  using IsConfigStruct = void;
  static constexpr const char* kType = "se3_ambc";
  double kp = 300.0;
  double kd = 100.0;
  double epsilon = 0.0;                    ///< required: the paper gives no value
  std::string model = "uncoupled16";       ///< uncoupled16 | coupled241
  std::string regressor_pose = "actual";   ///< actual (eq. 7) | desired (eqs. 9-10 as printed)
  Se3GainsConfig gains;
  Se3InitialConfig initial;
  template <class A>
  void Serialize(A* a) {
    a->Visit("kp", &kp);
    a->Visit("kd", &kd);
    a->Visit("epsilon", &epsilon, kRequired);
    a->Visit("model", &model);
    a->Visit("regressor_pose", &regressor_pose);
    a->Visit("gains", &gains, kRequired);
    a->Visit("initial", &initial);
    SerializeNominal(a);
  }
};

}  // namespace uvtrack::scenario
