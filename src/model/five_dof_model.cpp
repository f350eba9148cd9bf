// The 5-DOF diagonal model of seeds 003/004 (include/uvtrack/model/five_dof_model.hpp).
#include "uvtrack/model/five_dof_model.hpp"

#include <charconv>
#include <string>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/model/vehicle_model.hpp"

namespace uvtrack::model {

namespace {
constexpr int kUsedDofs[5] = {0, 1, 2, 4, 5};

/// The shortest text that reads back as exactly v (for a value pasted into a scenario).
std::string RoundTrip(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace

FiveDofModel FiveDofModelOf(const VehicleParams& vehicle, std::string_view who) {
  const VehicleModel vm(vehicle);  // throws when the vehicle is not physical
  const Matrix6& M = vm.M();
  const std::string w(who);
  for (int i : kUsedDofs) {
    for (int j = 0; j < 6; ++j) {
      if (j != i && M(i, j) != 0.0) {
        // The exact override that removes the coupling: diagonal M_RB and M_A with the same
        // diagonal (restoring and damping unchanged, so m1..m6, d_k and z_h W are the same).
        const Matrix6& M_RB = vm.M_RB();
        std::string rb = "[", ma = "[";
        for (int r = 0; r < 6; ++r) {
          rb += r ? ", [" : "[";
          for (int c = 0; c < 6; ++c) rb += (c ? ", " : "") + (r == c ? RoundTrip(M_RB(r, r)) : std::string("0"));
          rb += "]";
          ma += (r ? ", " : "") + RoundTrip(vehicle.M_A(r, r));
        }
        rb += "]";
        ma += "]";
        throw Error(w + ": the 5-DOF model of eq. (2) has a diagonal mass matrix (m1, m2, m3, m5, m6), but M_RB + M_A "
                    "of vehicle '" + vehicle.name + "' couples " + std::string(kDofNames[i]) + " and " +
                    std::string(kDofNames[j]) + " (entry (" + std::string(kDofNames[i]) + ", " + std::string(kDofNames[j]) +
                    ") = " + FormatNumber(M(i, j), 6) +
                    "; off-diagonal terms come from r_g and from coupled added mass). To use this vehicle, give the "
                    "controller a nominal model without the coupling and with the same diagonal, e.g. nominal_overrides: "
                    "{rigid_body: {mass_matrix: " + rb + "}, added_mass: " + ma +
                    "} (the off-diagonal terms are dropped; restoring forces and damping are unchanged)");
      }
    }
    if (!(M(i, i) > 0.0)) {
      throw Error(w + ": the generalized masses m1, m2, m3, m5, m6 of vehicle '" + vehicle.name + "' must be > 0 (" +
                  std::string(kDofNames[i]) + ": " + std::to_string(M(i, i)) + ")");
    }
  }
  FiveDofModel m;
  m.m1 = M(0, 0);
  m.m2 = M(1, 1);
  m.m3 = M(2, 2);
  m.m5 = M(4, 4);
  m.m6 = M(5, 5);
  m.d_lin = vehicle.D_lin.diagonal();
  m.d_quad = vehicle.D_quad;
  m.zhW = vehicle.r_g.z() * vehicle.weight - vehicle.r_b.z() * vehicle.buoyancy;
  return m;
}

void CheckFiveDofModel(const FiveDofModel& m, std::string_view who) {
  const std::string w(who);
  auto fail = [&](const std::string& key, const std::string& message, double v) {
    throw Error(w + ": " + key + ": " + message + " (got " + std::to_string(v) + ")");
  };
  const std::pair<const char*, double> masses[5] = {{"m1", m.m1}, {"m2", m.m2}, {"m3", m.m3}, {"m5", m.m5}, {"m6", m.m6}};
  for (const auto& [key, v] : masses) {
    if (!(std::isfinite(v) && v > 0.0)) fail(key, "must be finite and > 0", v);
  }
  for (int k : kUsedDofs) {
    const std::string dof(kDofNames[k]);
    if (!(std::isfinite(m.d_lin[k]) && m.d_lin[k] >= 0.0)) fail("d_lin." + dof, "must be finite and >= 0", m.d_lin[k]);
    if (!(std::isfinite(m.d_quad[k]) && m.d_quad[k] >= 0.0)) fail("d_quad." + dof, "must be finite and >= 0", m.d_quad[k]);
  }
  if (!std::isfinite(m.zhW)) fail("zhW", "must be finite", m.zhW);
}

}  // namespace uvtrack::model
