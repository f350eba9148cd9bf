// Plant perturbation (perturbation.hpp).
#include "uvtrack/model/perturbation.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "uvtrack/common/error.hpp"
#include "uvtrack/model/vehicle_model.hpp"

namespace uvtrack::model {
namespace {

constexpr const char* kGroups =
    "mass, inertia, added_mass, damping.linear, damping.quadratic, damping.coupled_quadratic, damping.terms, "
    "damping.hull, weight, buoyancy, r_g, r_b";

bool KnownGroup(const std::string& g) {
  for (const char* k : {"mass", "inertia", "added_mass", "damping.linear", "damping.quadratic",
                        "damping.coupled_quadratic", "damping.terms", "damping.hull", "weight", "buoyancy", "r_g", "r_b"}) {
    if (g == k) return true;
  }
  return false;
}

/// Scales a symmetric matrix as D A D with D = diag(sqrt(f)) (keeps definiteness).
void ScaleSymmetric(Matrix6* A, const Vector6& f) {
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) (*A)(i, j) *= std::sqrt(f[i] * f[j]);
}

}  // namespace

void ValidatePerturbation(const PerturbationSpec& spec) {
  if (!(spec.fraction >= 0.0 && spec.fraction < 1.0)) {
    throw Error::ForKey("fraction", "must be in [0, 1) (e.g. 0.1 for +-10 %)");
  }
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const std::string& name = spec.parameters[k];
    const std::string key = "parameters[" + std::to_string(k) + "]";
    if (std::find(spec.parameters.begin(), spec.parameters.begin() + static_cast<std::ptrdiff_t>(k), name) !=
        spec.parameters.begin() + static_cast<std::ptrdiff_t>(k)) {
      throw Error::ForKey(key, "parameter '" + name + "' listed twice");
    }
    if (!KnownGroup(name)) throw Error::ForKey(key, "unknown parameter '" + name + "'; use " + kGroups);
  }
}

VehicleParams PerturbVehicle(const VehicleParams& nominal, const PerturbationSpec& spec, std::uint64_t seed,
                             PerturbationFactors* factors) {
  ValidatePerturbation(spec);
  VehicleParams p = nominal;
  PerturbationFactors local;
  PerturbationFactors* out = factors ? factors : &local;
  out->clear();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-spec.fraction, spec.fraction);
  auto draw = [&](const std::string& label) {
    const double f = 1.0 + U(rng);
    out->push_back({label, f});
    return f;
  };
  auto draw6 = [&](const std::string& label) {
    Vector6 f;
    for (int i = 0; i < 6; ++i) f[i] = draw(label + "[" + std::to_string(i) + "]");
    return f;
  };
  for (const std::string& name : spec.parameters) {
    if (name == "mass") {
      const double f = draw("mass");
      p.mass *= f;
      if (!p.M_RB_override.isZero(0.0)) p.M_RB_override.topLeftCorner<3, 3>() *= f;
    } else if (name == "inertia") {
      Vector3 f;
      for (int i = 0; i < 3; ++i) f[i] = draw("inertia[" + std::to_string(i) + "]");
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) p.inertia(i, j) *= std::sqrt(f[i] * f[j]);
      if (!p.M_RB_override.isZero(0.0)) {
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) p.M_RB_override(3 + i, 3 + j) *= std::sqrt(f[i] * f[j]);
      }
    } else if (name == "added_mass") {
      ScaleSymmetric(&p.M_A, draw6("added_mass"));
    } else if (name == "damping.linear") {
      ScaleSymmetric(&p.D_lin, draw6("damping.linear"));
    } else if (name == "damping.quadratic") {
      p.D_quad = p.D_quad.cwiseProduct(draw6("damping.quadratic"));
    } else if (name == "damping.coupled_quadratic") {
      for (int i = 0; i < 6; ++i) p.D_coupled[i] *= draw("damping.coupled_quadratic[" + std::to_string(i) + "]");
    } else if (name == "damping.terms") {
      for (auto& t : p.hydro_terms) t.coeff *= draw("damping.terms." + t.name);
    } else if (name == "damping.hull") {
      // The hull's lift/drag and cross-flow forces, one factor each (drawn even when a term is off,
      // so that the factor list has the same shape for every vehicle).
      p.hull.ld_gain *= draw("damping.hull.lift_drag");
      p.hull.cf_gain *= draw("damping.hull.cross_flow");
    } else if (name == "weight") {
      p.weight *= draw("weight");
    } else if (name == "buoyancy") {
      p.buoyancy *= draw("buoyancy");
    } else if (name == "r_g") {
      for (int i = 0; i < 3; ++i) p.r_g[i] *= draw("r_g[" + std::to_string(i) + "]");
    } else if (name == "r_b") {
      for (int i = 0; i < 3; ++i) p.r_b[i] *= draw("r_b[" + std::to_string(i) + "]");
    }
  }
  for (const auto& issue : CheckVehicleParams(p)) {
    throw Error("the perturbed plant is not physical: " + issue.key + ": " + issue.message);
  }
  return p;
}

}  // namespace uvtrack::model
