// The reference as configured (reference::ReferenceSpec, include/uvtrack/reference/registry.hpp):
// BuildReference's checks name their key, the scenario layer locates a library check at
// reference.<key> on the line of that key, and the resolved scenario writes the spec back as it
// was given (a sinusoid's period stays a period, the virtual vehicle's model stays a name plus
// overrides).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "test_utilities/cli_runner.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/reference/registry.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::reference {
namespace {

const std::string kHead =
    "name: reference_spec_test\n"
    "vehicle: bluerov2_heavy\n"
    "controllers:\n"
    "  - {name: pid, type: pid, kp: [60, 60, 60, 20, 20, 20], kd: [80, 80, 80, 8, 8, 8]}\n"
    "simulation: {dt: 0.01, control_period: 0.02, duration: 2.0}\n";

scenario::Scenario Load(const std::string& reference) {
  return scenario::Scenario::FromText(kHead + reference, "test.yaml", testing::SourceDir());
}

/// what() of the error of loading `reference` ("" and a test failure when it loads).
std::string LoadError(const std::string& reference) {
  try {
    Load(reference);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no uvtrack::Error for\n" << reference;
  return "";
}

/// "test.yaml:<line of marker>:" with the line counted in kHead + reference.
std::string At(const std::string& reference, const std::string& marker) {
  const std::string text = kHead + reference;
  const auto pos = text.find(marker);
  EXPECT_NE(pos, std::string::npos) << marker;
  return "test.yaml:" + std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n')) + ":";
}

TEST(ReferenceSpec, LibraryChecksAreLocatedAtTheirKey) {
  struct Case {
    std::string reference, marker, key, hint;
  };
  const std::vector<Case> cases = {
      {"reference:\n  trajectory:\n    type: helix\n    radius: -1\n    omega: 0.1\n", "    radius: -1",
       "reference.trajectory.radius", "radius must be > 0"},
      {"reference:\n  trajectory:\n    type: sum_of_sinusoids\n    y:\n      terms:\n"
       "        - {amplitude: 0.1, omega: 0.5, period: 3}\n",
       "        - {amplitude", "reference.trajectory.y.terms[0]", "not both"},
      {"reference:\n  trajectory:\n    type: sum_of_sinusoids\n    z:\n      terms:\n"
       "        - amplitude: 0.1\n          period: -2\n",
       "          period: -2", "reference.trajectory.z.terms[0].period", "> 0"},
      {"reference:\n  attitude: fixed\n  fixed_attitude: [0, 1.6, 0]\n  trajectory: {type: constant, position: [0, 0, 1]}\n",
       "  fixed_attitude:", "reference.fixed_attitude", "pitch"},
      {"reference:\n  stages:\n    - trajectory: {type: constant, position: [0, 0, 1]}\n"
       "      end_time: -1\n    - trajectory: {type: constant, position: [0, 0, 2]}\n",
       "      end_time: -1", "reference.stages[0].end_time", "> 0"},
      {"reference:\n  stages:\n    - trajectory: {type: constant, position: [0, 0, 1]}\n      end_time: 1\n"
       "    - trajectory:\n        type: straight_line\n        velocity: [1, 0, 0]\n        duration: 0\n",
       "        duration: 0", "reference.stages[1].trajectory.duration", "duration must be > 0"},
      {"reference:\n  attitude: sideways\n  trajectory: {type: constant, position: [0, 0, 1]}\n", "  attitude: sideways",
       "reference.attitude", "trajectory, fixed, from_velocity or heading_from_velocity"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    const std::string m = LoadError(c.reference);
    EXPECT_EQ(m.find(At(c.reference, c.marker)), 0u) << m;
    EXPECT_NE(m.find(c.key + ": "), std::string::npos) << m;
    EXPECT_NE(m.find(c.hint), std::string::npos) << m;
  }
}

TEST(ReferenceSpec, VirtualVehicleModelErrorsAreLocatedAtTheirKey) {
  const std::string tail =
      "    segments:\n      - start: 0\n        surge:\n          hold: {target: 1, kp: 0.1}\n    duration: 5\n";
  {
    const std::string ref = "reference:\n  trajectory:\n    type: virtual_vehicle\n    model:\n      vehicle: seed4_auv\n"
                            "      m11: -3\n" + tail;
    const std::string m = LoadError(ref);
    EXPECT_EQ(m.find(At(ref, "      m11: -3")), 0u) << m;
    EXPECT_NE(m.find("reference.trajectory.model.m11: must be finite and > 0"), std::string::npos) << m;
  }
  {
    const std::string ref = "reference:\n  trajectory:\n    type: virtual_vehicle\n    model:\n      vehicle: no_such_auv\n" + tail;
    const std::string m = LoadError(ref);
    EXPECT_EQ(m.find(At(ref, "      vehicle: no_such_auv")), 0u) << m;
    EXPECT_NE(m.find("reference.trajectory.model.vehicle: "), std::string::npos) << m;
    EXPECT_NE(m.find("no_such_auv"), std::string::npos) << m;
  }
  {
    const std::string ref = "reference:\n  trajectory:\n    type: virtual_vehicle\n    model:\n      vehicle: vehicles/seed4_auv.yaml\n" + tail;
    const std::string m = LoadError(ref);
    EXPECT_NE(m.find("reference.trajectory.model.vehicle: give a shipped vehicle name or an absolute path"),
              std::string::npos)
        << m;
  }
  {
    const std::string ref = "reference:\n  trajectory:\n    type: virtual_vehicle\n    model:\n      m11: 100\n" + tail;
    const std::string m = LoadError(ref);
    EXPECT_NE(m.find("reference.trajectory.model: give 'vehicle'"), std::string::npos) << m;
    EXPECT_NE(m.find("missing m22"), std::string::npos) << m;
  }
  {
    const std::string ref = "reference:\n  trajectory:\n    type: virtual_vehicle\n    model: {vehicle: seed4_auv}\n"
                            "    velocity: [1, 0, 0]\n" + tail;
    const std::string m = LoadError(ref);
    EXPECT_EQ(m.find(At(ref, "    velocity: [1, 0, 0]")), 0u) << m;
    EXPECT_NE(m.find("reference.trajectory.velocity: expected 5 values"), std::string::npos) << m;
  }
}

TEST(ReferenceSpec, TheResolvedScenarioWritesTheSpecBackAsGiven) {
  const std::string ref =
      "reference:\n  attitude: fixed\n  fixed_attitude: [0, 0.1, 0.5]\n  trajectory:\n    type: sum_of_sinusoids\n"
      "    x:\n      terms:\n        - {amplitude: 0.5, period: 7}\n        - {amplitude: 0.1, omega: 0.3}\n";
  const scenario::Scenario s = Load(ref);
  const std::string resolved = s.ResolvedYaml();
  EXPECT_NE(resolved.find("        - amplitude: 0.5\n          period: 7\n          phase: 0\n"), std::string::npos)
      << resolved;
  EXPECT_NE(resolved.find("        - amplitude: 0.1\n          omega: 0.3\n"),
            std::string::npos)
      << resolved;
  EXPECT_NE(resolved.find("  attitude: fixed\n  fixed_attitude: [0, 0.1, 0.5]\n"), std::string::npos) << resolved;
  // It loads again and resolves to itself.
  const scenario::Scenario again = scenario::Scenario::FromText(resolved, "resolved.yaml", testing::SourceDir());
  EXPECT_EQ(again.ResolvedYaml(), resolved);
}

TEST(ReferenceSpec, BuildReferenceNamesItsKeys) {
  ReferenceSpec spec;
  auto key_of = [](const ReferenceSpec& s) -> std::string {
    try {
      BuildReference(s, TrajectoryBuildContext{});
    } catch (const Error& e) {
      return e.key();
    }
    ADD_FAILURE() << "no uvtrack::Error";
    return "?";
  };
  EXPECT_EQ(key_of(spec), "");  // neither trajectory nor stages
  spec.trajectory = ConstantParams{};
  EXPECT_NO_THROW(BuildReference(spec, TrajectoryBuildContext{}));
  spec.stages.resize(1);
  EXPECT_EQ(key_of(spec), "");  // both
  spec.stages.clear();
  spec.fixed_attitude = Vector3(0.0, -1.6, 0.0);
  EXPECT_EQ(key_of(spec), "fixed_attitude");
  spec.fixed_attitude.setZero();
  HelixParams bad;
  bad.radius = -2.0;
  spec.trajectory = bad;
  EXPECT_EQ(key_of(spec), "trajectory.radius");
  spec.trajectory.reset();
  spec.stages.resize(3);
  spec.stages[0].end_time = 5.0;
  EXPECT_EQ(key_of(spec), "stages[1]");  // a stage but the last without end_time
  spec.stages[1].end_time = 2.0;
  spec.stages[2].end_radius = -0.5;
  EXPECT_EQ(key_of(spec), "stages[2].end_radius");
  spec.stages[2].end_radius = 0.5;
  spec.stages[1].end_depth = -1.0;
  EXPECT_EQ(key_of(spec), "stages[1].end_depth");
  spec.stages[1].end_depth = 3.0;
  spec.stages[1].end_radius = 1.0;
  EXPECT_EQ(key_of(spec), "stages[1].end_depth");  // not both
  spec.stages[1].end_radius = 0.0;
  spec.stages[1].end_time.reset();  // a depth stage needs no end_time
  spec.stages[0].relative = true;
  EXPECT_EQ(key_of(spec), "stages[0].relative");
  spec.stages[0].relative = false;
  spec.stages[1].relative = true;
  const auto gen = BuildReference(spec, TrajectoryBuildContext{});
  EXPECT_EQ(gen->num_stages(), 3);
}

TEST(ReferenceSpec, AttitudeModeNames) {
  for (AttitudeMode m : {AttitudeMode::kTrajectory, AttitudeMode::kFixed, AttitudeMode::kFromVelocity,
                         AttitudeMode::kHeadingFromVelocity}) {
    EXPECT_EQ(EnumFromName<AttitudeMode>(EnumName(m)), m);
  }
  EXPECT_EQ(EnumName(AttitudeMode::kHeadingFromVelocity), "heading_from_velocity");
  EXPECT_FALSE(EnumFromName<AttitudeMode>("sideways").has_value());
}

}  // namespace
}  // namespace uvtrack::reference
