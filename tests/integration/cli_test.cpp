// Integration tests of the uvtrack command-line tool (apps/uvtrack/main.cpp), run as a child
// process (tests/test_utilities/cli_runner.hpp).
//
//  - Bad input (design guide §4, §5): every class of malformed scenario or command line exits 2
//    with a message on stderr that names file:line (where the input has lines), the key path and
//    what to change, prints nothing on stdout and writes NOTHING: the --out folder is two levels
//    below a folder that does not exist, and that folder must still not exist afterwards (no
//    output folder, no parent folder, no staging folder).
//  - Good paths: the output folder layout of `run` and `compare`, bit-identical logs for the same
//    scenario and seed, --set, the re-runnable resolved scenario, validate, list, show, --help.
//  - A diverging run exits 3 and still writes its log (up to the divergence) and its metrics.
//
// Every simulated run is a few seconds of simulated time with --no-plots (one test draws plots).
//
// Tests marked "Regression:" guard defects that this file found and that were fixed in src/.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <initializer_list>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "test_utilities/cli_runner.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/output/plots.hpp"

namespace uvtrack {
namespace {

namespace fs = std::filesystem;
using testing::CliOptions;
using testing::CliResult;
using testing::ListDir;
using testing::ReadFile;
using testing::RunCli;
using testing::SourceDir;
using testing::TempDir;
using testing::WriteFile;

// ---- the base scenario: valid, 3 s simulated, two controllers; sections kept apart so that a
// test can drop one ----

const std::string kHead =
    "name: cli_test\n"
    "description: small scenario for the CLI tests\n"
    "vehicle: bluerov2_heavy\n";
const std::string kReference =
    "reference:\n"
    "  trajectory:\n"
    "    type: helix\n"
    "    centre: [0, 0, 1]\n"
    "    radius: 2.0\n"
    "    omega: 0.1\n";
const std::string kControllers =
    "controllers:\n"
    "  - name: pid\n"
    "    type: pid\n"
    "    kp: [60, 60, 60, 20, 20, 20]\n"
    "    ki: [6, 6, 6, 2, 2, 2]\n"
    "    kd: [80, 80, 80, 8, 8, 8]\n"
    "  - name: ct\n"
    "    type: computed_torque\n"
    "    kp: [1, 1, 1, 4, 4, 4]\n"
    "    kd: [2, 2, 2, 4, 4, 4]\n";
const std::string kSimulation =
    "simulation:\n"
    "  dt: 0.01\n"
    "  control_period: 0.02\n"
    "  duration: 3.0\n";
const std::string kSeed = "seed: 3\n";
const std::string kBase = kHead + kReference + kControllers + kSimulation + kSeed;

/// Plant perturbation only (no other random process): the seed changes the plant, nothing else.
const std::string kPerturbation =
    "perturbation:\n"
    "  fraction: 0.2\n"
    "  parameters: [mass, added_mass, damping.linear, damping.quadratic]\n";
/// A stochastic (Gauss-Markov) current: the seed also drives a random process during the run.
const std::string kRandomCurrent =
    "environment:\n"
    "  current: {type: gauss_markov, speed: {mean: 0.1, mu: 0.5, sigma: 0.05}}\n";

bool Contains(std::string_view text, std::string_view part) { return text.find(part) != std::string_view::npos; }

/// `text` with each `old` (which must occur exactly once) replaced by `new`.
std::string Edit(std::string text, std::initializer_list<std::pair<std::string_view, std::string_view>> edits) {
  for (const auto& [from, to] : edits) {
    const auto pos = text.find(from);
    if (pos == std::string::npos || text.find(from, pos + 1) != std::string::npos) {
      throw std::logic_error("test bug: '" + std::string(from) + "' must occur exactly once");
    }
    text.replace(pos, from.size(), to);
  }
  return text;
}

/// 1-based number of the line of `text` that contains `marker` (which must occur exactly once).
int LineOf(const std::string& text, std::string_view marker) {
  const auto pos = text.find(marker);
  if (pos == std::string::npos || text.find(marker, pos + 1) != std::string::npos) {
    throw std::logic_error("test bug: marker '" + std::string(marker) + "' must occur exactly once");
  }
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

/// True when `err` names `file` at `line`: "<file>:<line>:" or "<file> (<label>):<line>:" (the label
/// is used for keys that came from vehicle_overrides).
bool NamesFileLine(const std::string& err, const std::string& file, int line) {
  std::string tail(1, ':');  // built with += (GCC 12 warns falsely on ":" + std::string, PR 105329)
  tail += std::to_string(line);
  tail += ':';
  for (auto pos = err.find(file); pos != std::string::npos; pos = err.find(file, pos + 1)) {
    std::size_t q = pos + file.size();
    if (err.compare(q, 2, " (") == 0) {
      const auto close = err.find(')', q);
      if (close == std::string::npos) continue;
      q = close + 1;
    }
    if (err.compare(q, tail.size(), tail) == 0) return true;
  }
  return false;
}

/// What a bad-input message must contain.
struct Expected {
  std::string file;                ///< the file the message must name ("" = none)
  int line = 0;                    ///< its line (0 = the message must not need one)
  std::string key;                 ///< key path, written "<key>: " in the message ("" = none)
  std::vector<std::string> hints;  ///< further fragments: the offending value, what to change
};

/// Exit code 2, the message, nothing on stdout, and `out_root` (the --out folder's grandparent)
/// still absent.
void ExpectBadInput(const CliResult& r, const Expected& e, const fs::path& out_root) {
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_FALSE(r.signaled) << r.Describe();
  EXPECT_TRUE(r.out.empty()) << "nothing may be printed on stdout on bad input\n" << r.Describe();
  if (!e.file.empty()) {
    if (e.line > 0) {
      EXPECT_TRUE(NamesFileLine(r.err, e.file, e.line)) << "expected " << e.file << ":" << e.line << "\n"
                                                        << r.Describe();
    } else {
      EXPECT_TRUE(Contains(r.err, e.file)) << "expected the file " << e.file << "\n" << r.Describe();
    }
  }
  if (!e.key.empty()) {
    EXPECT_TRUE(Contains(r.err, e.key + ": ")) << "expected key path " << e.key << "\n" << r.Describe();
  }
  for (const auto& h : e.hints) {
    EXPECT_TRUE(Contains(r.err, h)) << "expected '" << h << "'\n" << r.Describe();
  }
  EXPECT_FALSE(fs::exists(out_root)) << "bad input wrote into " << out_root << ":\n"
                                     << [&] {
                                          std::string s;
                                          for (const auto& n : ListDir(out_root, true)) s += "  " + n + "\n";
                                          return s;
                                        }();
}

std::vector<std::string> ShippedVehicles() {
  std::vector<std::string> names;
  for (const auto& n : ListDir(SourceDir() / "vehicles")) {
    if (fs::path(n).extension() == ".yaml") names.push_back(fs::path(n).stem().string());
  }
  return names;
}

/// The shipped BlueROV2 Heavy file renamed to `name` (a vehicle file a test may break).
std::string VehicleText(const std::string& name) {
  return Edit(ReadFile(SourceDir() / "vehicles" / "bluerov2_heavy.yaml"),
              {{"name: bluerov2_heavy\n", "name: " + name + "\n"}});
}

class CliTest : public ::testing::Test {
 protected:
  /// Writes a scenario (or vehicle) file into the test's scenario folder.
  fs::path Write(const std::string& text, const std::string& name = "scenario.yaml") const {
    const fs::path p = dir_ / "scenarios" / name;
    WriteFile(p, text);
    return p;
  }
  /// Never created by a test: "nothing written" means it still does not exist.
  fs::path OutRoot() const { return dir_ / "out_root"; }
  fs::path Out() const { return OutRoot() / "results" / "run"; }

  /// `uvtrack run <file> --out Out() --no-plots -q [extra]`.
  CliResult Run(const fs::path& file, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {"run", file.string(), "--out", Out().string(), "--no-plots", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCli(args);
  }
  /// Writes `text` as scenario.yaml, runs it and checks the bad-input contract.
  void ExpectRunRejected(const std::string& text, Expected e, std::vector<std::string> extra = {}) {
    const fs::path f = Write(text);
    if (e.file == "<scenario>") e.file = f.string();
    ExpectBadInput(Run(f, std::move(extra)), e, OutRoot());
  }
  /// Path used for the scenario file by ExpectRunRejected.
  std::string ScenarioPath() const { return (dir_ / "scenarios" / "scenario.yaml").string(); }

  TempDir dir_{"uvtrack_cli_test"};
};

// =============================================================================================
// Bad input: unknown keys
// =============================================================================================

TEST_F(CliTest, UnknownTopLevelKey) {
  const std::string text = kBase + "colour: red\n";
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "colour: red"), "colour",
                           {"unknown key 'colour'", "allowed here", "simulation"}});
}

TEST_F(CliTest, FaultOnAnUnknownActuatorOrOutsideTheRun) {
  // docs/faults.md §1: exit 2 with the file, the fault's line and key, the actuators to choose from.
  const std::string unknown = kBase + "faults:\n  - {type: failed, actuator: T9, at: 1.0}\n";
  ExpectRunRejected(unknown, {"<scenario>", LineOf(unknown, "  - {type: failed, actuator: T9"), "faults[0].actuator",
                              {"unknown actuator 'T9'", "T1", "T8"}});
  const std::string late = kBase + "faults:\n  - {type: failed, actuator: T1, at: 1000.0}\n";
  ExpectRunRejected(late, {"<scenario>", LineOf(late, "  - {type: failed, actuator: T1"), "faults[0].at",
                           {"0 <= at < simulation.duration"}});
}

TEST_F(CliTest, UnknownNestedKey) {
  const std::string text = Edit(kBase, {{"  dt: 0.01\n", "  dtt: 0.01\n"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  dtt:"), "simulation.dtt",
                           {"unknown key 'dtt'", "allowed here", "control_period, dt, duration"}});
}

TEST_F(CliTest, UnknownKeyInsideControllerEntry) {
  const std::string text =
      Edit(kBase, {{"    kd: [80, 80, 80, 8, 8, 8]\n", "    kd: [80, 80, 80, 8, 8, 8]\n    kpp: 3\n"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "    kpp: 3"), "controllers[0].kpp",
                           {"unknown key 'kpp'", "allowed here", "kp"}});
}

TEST_F(CliTest, UnknownKeyInsideVehicleFile) {
  const std::string vehicle = Edit(VehicleText("test_rov"), {{"  r_g: [0, 0, 0]\n", "  r_g: [0, 0, 0]\n  colour: red\n"}});
  const fs::path vf = Write(vehicle, "test_rov.yaml");
  ExpectRunRejected(Edit(kBase, {{"vehicle: bluerov2_heavy", "vehicle: ./test_rov.yaml"}}),
                    {vf.filename().string(), LineOf(vehicle, "  colour: red"), "rigid_body.colour",
                     {"unknown key 'colour'", "allowed here", "mass"}});
}

// Regression: keys merged from vehicle_overrides used to lose their location (YAML::Clone drops
// marks); they are now reported at their line of the scenario, under vehicle_overrides.
TEST_F(CliTest, UnknownKeyInVehicleOverrides) {
  const std::string text = kBase + "vehicle_overrides:\n  rigid_body:\n    masss: 3\n";
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "    masss: 3"), "vehicle_overrides.rigid_body.masss",
                           {"unknown key 'masss'", "allowed here", "mass"}});
}

// Regression: yaml-cpp accepts a key written twice in one mapping and keeps one value silently.
TEST_F(CliTest, DuplicateKeyIsRejected) {
  const std::string text = Edit(kBase, {{"  dt: 0.01\n", "  dt: 0.01\n  dt: 0.5\n"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  dt: 0.5"), "simulation.dt", {"duplicate key 'dt'"}});
}

// =============================================================================================
// Bad input: missing required keys, wrong types, YAML syntax
// =============================================================================================

TEST_F(CliTest, MissingSimulationDuration) {
  const std::string text = Edit(kBase, {{"  duration: 3.0\n", ""}});
  // A missing key is reported at its mapping, whose location is that of its first key.
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  dt: 0.01"), "simulation.duration",
                           {"missing required key 'duration'"}});
}

TEST_F(CliTest, MissingControllers) {
  ExpectRunRejected(kHead + kReference + kSimulation + kSeed,
                    {"<scenario>", 1, "controllers", {"missing required key 'controllers'"}});
}

TEST_F(CliTest, MissingHelixRadius) {
  const std::string text = Edit(kBase, {{"    radius: 2.0\n", ""}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "    type: helix"), "reference.trajectory.radius",
                           {"missing required key 'radius'"}});
}

TEST_F(CliTest, StringWhereANumberIsExpected) {
  const std::string text = Edit(kBase, {{"  duration: 3.0", "  duration: fast"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  duration: fast"), "simulation.duration",
                           {"expected a number", "'fast'"}});
}

TEST_F(CliTest, ListOfWrongLength) {
  const std::string text = Edit(kBase, {{"    kp: [60, 60, 60, 20, 20, 20]", "    kp: [60, 60, 60, 20, 20]"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "    kp: [60, 60, 60, 20, 20]"), "controllers[0].kp",
                           {"expected a list of 6 numbers"}});
}

TEST_F(CliTest, BrokenYamlSyntaxReportsTheLine) {
  const std::string text = Edit(kBase, {{"  control_period: 0.02", "  control_period: 0.02: 3"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  control_period: 0.02: 3"), "", {"YAML syntax error"}});
}

// =============================================================================================
// Bad input: unknown names (vehicle, controller type, trajectory type, DOF)
// =============================================================================================

TEST_F(CliTest, UnknownVehicleListsTheShippedVehicles) {
  Expected e{"<scenario>", 3, "vehicle", {"unknown vehicle 'bluerov3'", "path to a vehicle file"}};
  const auto shipped = ShippedVehicles();
  ASSERT_GE(shipped.size(), 1u);
  for (const auto& v : shipped) e.hints.push_back(v);
  ExpectRunRejected(Edit(kBase, {{"vehicle: bluerov2_heavy", "vehicle: bluerov3"}}), e);
}

TEST_F(CliTest, UnknownControllerType) {
  const std::string text = Edit(kBase, {{"    type: computed_torque", "    type: lqr"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "    type: lqr"), "controllers[1].type",
                           {"unknown type 'lqr'", "pid", "computed_torque", "torpedo_autopilot"}});
}

TEST_F(CliTest, UnknownTrajectoryType) {
  const std::string text = Edit(kBase, {{"    type: helix", "    type: spiral"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "    type: spiral"), "reference.trajectory.type",
                           {"unknown type 'spiral'", "sum_of_sinusoids", "helix", "cosine_path", "straight_line",
                            "constant"}});
}

TEST_F(CliTest, UnknownDofName) {
  const std::string kDofHint = "use surge, sway, heave, roll, pitch or yaw";
  struct Case {
    std::string text, marker, key, bad;
  };
  const std::vector<Case> cases = {
      {kBase + "locked_dofs: [rol]\n", "locked_dofs:", "locked_dofs[0]", "'rol'"},
      {kBase + "environment:\n  disturbances:\n    - {dof: surg, constant: 1.0}\n", "{dof: surg",
       "environment.disturbances[0].dof", "'surg'"},
      {kBase + "actuation:\n  type: generalized_force\n  dofs: [surge, swey]\n", "  dofs: [surge, swey]",
       "actuation.dofs[1]", "'swey'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.key);
    ExpectRunRejected(c.text, {"<scenario>", LineOf(c.text, c.marker), c.key, {"unknown DOF " + c.bad, kDofHint}});
  }
}

// =============================================================================================
// Bad input: non-physical values
// =============================================================================================

// M = M_RB + M_A with X_udot-magnitude -30 kg: M(0,0) = 13.5 - 30 = -16.5 kg < 0 on a diagonal
// M, so M has the negative eigenvalue -16.5 and is not positive definite.
TEST_F(CliTest, MassMatrixNotPositiveDefiniteInVehicleFile) {
  const std::string vehicle = Edit(VehicleText("test_rov"), {{"added_mass: [6.36,", "added_mass: [-30,"}});
  const fs::path vf = Write(vehicle, "test_rov.yaml");
  ExpectRunRejected(Edit(kBase, {{"vehicle: bluerov2_heavy", "vehicle: ./test_rov.yaml"}}),
                    {vf.filename().string(), LineOf(vehicle, "added_mass: [-30,"), "added_mass",
                     {"not positive definite", "-16.5", "magnitudes", "signs"}});
}

// Regression: used to be reported at "<scenario> (vehicle_overrides):1:1".
TEST_F(CliTest, MassMatrixNotPositiveDefiniteViaVehicleOverrides) {
  const std::string text = kBase + "vehicle_overrides:\n  added_mass: [-30, 7.12, 18.68, 0.189, 0.135, 0.222]\n";
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  added_mass: [-30"), "vehicle_overrides.added_mass",
                           {"not positive definite", "-16.5", "signs"}});
}

// Regression: an error inside an inline vehicle used to be reported at "<scenario>:1:1".
TEST_F(CliTest, InlineVehicleErrorNamesItsLine) {
  // The vehicle file's mapping, indented under `vehicle:` (comment lines dropped).
  const std::string v = VehicleText("inline_rov");
  std::string inline_vehicle;
  for (std::size_t pos = 0; pos < v.size();) {
    const auto nl = v.find('\n', pos);
    const std::string line = v.substr(pos, nl - pos);
    if (!line.empty() && line[0] != '#') inline_vehicle += "  " + line + "\n";
    pos = nl == std::string::npos ? v.size() : nl + 1;
  }
  inline_vehicle = Edit(inline_vehicle, {{"    mass: 13.5\n", "    mass: -13.5\n"}});
  const std::string text = Edit(kBase, {{"vehicle: bluerov2_heavy\n", "vehicle:\n" + inline_vehicle}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "    mass: -13.5"), "vehicle.rigid_body.mass",
                           {"mass must be positive", "-13.5"}});
}

TEST_F(CliTest, NonPositiveMassInVehicleFile) {
  const std::string vehicle = Edit(VehicleText("test_rov"), {{"  mass: 13.5\n", "  mass: 0\n"}});
  const fs::path vf = Write(vehicle, "test_rov.yaml");
  ExpectRunRejected(Edit(kBase, {{"vehicle: bluerov2_heavy", "vehicle: ./test_rov.yaml"}}),
                    {vf.filename().string(), LineOf(vehicle, "  mass: 0\n"), "rigid_body.mass",
                     {"mass must be positive", "got 0 kg"}});
}

TEST_F(CliTest, NonPositiveMassViaVehicleOverrides) {
  const std::string text = kBase + "vehicle_overrides:\n  rigid_body: {mass: -2}\n";
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  rigid_body: {mass: -2}"), "vehicle_overrides.rigid_body.mass",
                           {"mass must be positive", "-2"}});
}

TEST_F(CliTest, NonPositiveTimeStep) {
  for (const std::string bad : {"0", "-0.01"}) {
    SCOPED_TRACE("dt = " + bad);
    const std::string text = Edit(kBase, {{"  dt: 0.01", "  dt: " + bad}});
    ExpectRunRejected(text, {"<scenario>", LineOf(text, "  dt: " + bad + "\n"), "simulation.dt",
                             {"dt must be > 0 s"}});
  }
}

TEST_F(CliTest, ControlPeriodNotAMultipleOfDt) {
  const std::string text = Edit(kBase, {{"  control_period: 0.02", "  control_period: 0.015"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  control_period: 0.015"), "simulation.control_period",
                           {"integer multiple of dt"}});
}

// Linear damping -13.7 N s/m in surge: D_lin has a negative eigenvalue, so D_lin puts energy in.
TEST_F(CliTest, NonDissipativeLinearDampingInVehicleFile) {
  const std::string vehicle =
      Edit(VehicleText("test_rov"), {{"  linear: [13.7, 0, 33.0, 0, 0.8, 0]", "  linear: [-13.7, 0, 33.0, 0, 0.8, 0]"}});
  const fs::path vf = Write(vehicle, "test_rov.yaml");
  ExpectRunRejected(Edit(kBase, {{"vehicle: bluerov2_heavy", "vehicle: ./test_rov.yaml"}}),
                    {vf.filename().string(), LineOf(vehicle, "  linear: [-13.7"), "damping.linear",
                     {"dissipative", "magnitudes"}});
}

TEST_F(CliTest, NonDissipativeLinearDampingViaVehicleOverrides) {
  const std::string text = kBase + "vehicle_overrides:\n  damping:\n    linear: [-13.7, 0, 33.0, 0, 0.8, 0]\n";
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "    linear: [-13.7"), "vehicle_overrides.damping.linear",
                           {"dissipative"}});
}

TEST_F(CliTest, InvertedActuationLimits) {
  const std::string text = kBase + "actuation:\n  type: generalized_force\n  limits: {surge: [5, -5]}\n";
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  limits: {surge"), "actuation.limits.surge",
                           {"inverted limits", "min <= max"}});
}

TEST_F(CliTest, ThrusterMinAboveMax) {
  const std::string text =
      kBase +
      "actuation:\n  type: thrusters\n  thrusters:\n"
      "    - {name: T1, position: [0, 0, 0], direction: [1, 0, 0], min: 10, max: -10}\n";
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "    - {name: T1"), "actuation.thrusters[0]",
                           {"inverted thrust limits", "min must be < max"}});
}

TEST_F(CliTest, PerturbationFractionOutOfRange) {
  for (const std::string bad : {"1.5", "-0.1"}) {
    SCOPED_TRACE("fraction = " + bad);
    const std::string text = kBase + "perturbation:\n  fraction: " + bad + "\n  parameters: [added_mass]\n";
    ExpectRunRejected(text, {"<scenario>", LineOf(text, "  fraction: "), "perturbation.fraction",
                             {"must be in [0, 1)"}});
  }
}

TEST_F(CliTest, ReferenceWithBothTrajectoryAndStages) {
  const std::string text =
      Edit(kBase, {{"reference:\n", "reference:\n  stages:\n    - trajectory: {type: constant, position: [0, 0, 1]}\n"}});
  ExpectRunRejected(text, {"<scenario>", LineOf(text, "  stages:"), "reference",
                           {"exactly one of 'trajectory'", "'stages'"}});
}

// BUG: the `metrics` section is not validated when the scenario is loaded. `validate` accepts
// metrics: {t_from: 60} with a 3 s run, {t_from: 2, t_to: 1} or {settling_band: -1}; `run` then
// simulates, fails in the metrics layer with a message without file, line or key path
// ("error: metrics: window [60, inf] s contains no log samples (the log spans [0, 3] s)") and,
// although it exits 2, has already created the --out parent folders (Staging is constructed
// before the run). Suggested fix: in LoadImpl (src/scenario/scenario.cpp) check the metric window
// against the simulation section through the SourceMap: t_from < duration, t_to > t_from
// (t_to may exceed duration or be omitted), settling_band > 0 and finite; each failure at its key
// (metrics.t_from, metrics.t_to, metrics.settling_band).
// Regression: the metrics window used to be checked only after the run, without a key or line.
TEST_F(CliTest, MetricWindowIsValidatedAtLoad) {
  struct Case {
    std::string metrics, marker, key, hint;
  };
  const std::vector<Case> cases = {
      {"metrics:\n  t_from: 60\n", "  t_from: 60", "metrics.t_from", "duration"},
      {"metrics:\n  t_from: 2\n  t_to: 1\n", "  t_to: 1", "metrics.t_to", "t_from"},
      {"metrics:\n  settling_band: -1\n", "  settling_band: -1", "metrics.settling_band", "> 0"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.key);
    const std::string text = kBase + c.metrics;
    const fs::path f = Write(text);
    const Expected e{f.string(), LineOf(text, c.marker), c.key, {c.hint}};
    ExpectBadInput(Run(f), e, OutRoot());
    ExpectBadInput(RunCli({"validate", f.string(), "-q"}), e, OutRoot());
  }
}

// Hardening reproducers (issue 14 items 6-9): accepted by validate, then wrong or refused later
// without a location. Each is now refused by validate and run alike, at its key and line.
TEST_F(CliTest, SimulationSettingsThatRunWouldRejectAreRefusedByValidate) {
  struct Case {
    std::string from, to, marker, key, hint;
  };
  // kBase: dt 0.01, control_period 0.02, duration 3.0 (the window must hold a log sample: 0.02 s).
  const std::vector<Case> cases = {
      {"  dt: 0.01\n", "  dt: 10\n", "  duration: 3.0", "simulation.duration", "shorter than one plant step"},
      {"  duration: 3.0\n", "  duration: 3.0\n  log_period: 4\n", "  log_period: 4", "simulation.log_period",
       "must not exceed the run's duration"},
      {"  control_period: 0.02\n", "  control_period: 1e17\n", "  control_period: 1e17",
       "simulation.control_period", "must not exceed the run's duration = 3 s"},
      {"  control_period: 0.02\n", "  control_period: .inf\n", "  control_period: .inf",
       "simulation.control_period", "must not exceed"},
      {"  duration: 3.0\n", "  duration: .inf\n", "  duration: .inf", "simulation.duration", "must be a finite"},
      {"seed: 3\n", "seed: 3\nmetrics: {t_from: 1.001, t_to: 1.009}\n", "metrics: {t_from", "metrics.t_to",
       "holds no logged sample"},
      {"seed: 3\n", "seed: 3\ninitial_state: {position: [0, .inf, 0]}\n", "initial_state: {position",
       "initial_state.position", "must be finite"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.key + " <- " + c.to);
    const std::string text = Edit(kBase, {{c.from, c.to}});
    const fs::path f = Write(text);
    const Expected e{f.string(), LineOf(text, c.marker), c.key, {c.hint}};
    ExpectBadInput(Run(f), e, OutRoot());
    ExpectBadInput(RunCli({"validate", f.string(), "-q"}), e, OutRoot());
  }
}

TEST_F(CliTest, ASecondYamlDocumentIsRefused) {
  const std::string text = kBase + "---\nname: other\n";
  const fs::path f = Write(text);
  ExpectBadInput(Run(f), {f.string(), LineOf(text, "name: other"), "", {"a second YAML document"}}, OutRoot());
}

// =============================================================================================
// Bad input: the command line
// =============================================================================================

TEST_F(CliTest, SetWithoutEquals) {
  ExpectRunRejected(kBase, {"", 0, "--set simulation.duration", {"expected dotted.key=value"}},
                    {"--set", "simulation.duration"});
}

TEST_F(CliTest, SetOnNestedKeyMakesTheScenarioInvalid) {
  ExpectRunRejected(kBase, {"--set simulation.dt=-0.01", 0, "simulation.dt", {"dt must be > 0 s"}},
                    {"--set", "simulation.dt=-0.01"});
  ExpectRunRejected(kBase, {"--set controllers[0].kp=[1,2]", 0, "controllers[0].kp", {"expected a list of 6 numbers"}},
                    {"--set", "controllers[0].kp=[1,2]"});
}

// Hardening reproducers: malformed key paths and empty values are refused (exit 2, nothing written)
// instead of an internal error, a silently ignored segment or a reset to the default.
TEST_F(CliTest, MalformedSetKeyPathsAreRefused) {
  const struct {
    const char* set;
    const char* hint;
  } cases[] = {
      {"controllers[99999999999999999999].kp=1", "is not a number from 0 to"},
      {"controllers[-1].kp=1", "is not a number from 0 to"},
      {"simulation..dt=0.5", "empty key between two '.'"},
      {".seed=9", "the key path starts with '.'"},
      {"seed.=9", "the key path ends with '.'"},
      {"simulation]dt=1", "unbalanced ']'"},
      {"[0].kp=1", "'[' must follow a key"},
      {"controllers[0]kp=1", "expected '.' or '[' after ']'"},
      {"simulation.dt=", "no value after '='"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.set);
    ExpectRunRejected(kBase, {"", 0, "", {std::string("--set ") + c.set, c.hint}}, {"--set", c.set});
  }
}

/// A hang fails these tests within 30 s instead of the default 120 s.
const CliOptions kShortTimeout{.cwd = std::nullopt, .env = {}, .clear_data_dir = true, .timeout_seconds = 30,
                               .signal_after_seconds = 0.0, .signal_number = 0};

TEST_F(CliTest, OutAtTheRootOrEmptyOrTooLongIsRefused) {
  const fs::path f = Write(kBase);
  for (const std::string out : {"/", "//", "/.", ""}) {
    SCOPED_TRACE("--out '" + out + "'");
    for (const char* command : {"run", "compare"}) {
      const CliResult r = RunCli({command, f.string(), "--out", out, "--no-plots", "-q"}, kShortTimeout);
      EXPECT_FALSE(r.timed_out) << r.Describe();
      EXPECT_EQ(r.exit_code, 2) << r.Describe();
      EXPECT_TRUE(Contains(r.err, "--out")) << r.Describe();
    }
  }
  const std::string long_component(300, 'a');
  const CliResult r = RunCli({"run", f.string(), "--out", (OutRoot() / long_component).string(), "--no-plots", "-q"});
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "is too long (300 bytes")) << r.Describe();
  EXPECT_FALSE(fs::exists(OutRoot()));
}

TEST_F(CliTest, DevicesAndFifosAreNotReadAsInputFiles) {
  // /dev/zero never ends and a FIFO blocks: both are refused before reading.
  const CliResult show = RunCli({"show", "vehicle", "/dev/zero"}, kShortTimeout);
  EXPECT_FALSE(show.timed_out) << show.Describe();
  EXPECT_EQ(show.exit_code, 2) << show.Describe();
  EXPECT_TRUE(Contains(show.err, "'/dev/zero' is not a regular file")) << show.Describe();
  const std::string on_zero = Edit(kBase, {{"vehicle: bluerov2_heavy\n", "vehicle: /dev/zero\n"}});
  ExpectRunRejected(on_zero, {"<scenario>", LineOf(on_zero, "vehicle: /dev/zero"), "vehicle",
                              {"'/dev/zero' is not a regular file"}});
  const fs::path fifo = dir_ / "scenarios" / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CliResult r = RunCli({"validate", fifo.string()}, kShortTimeout);
  EXPECT_FALSE(r.timed_out) << r.Describe();
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "not a regular file")) << r.Describe();
}

// Regression: a --set value has no lines; its errors used to read "--set simulation.dt=-0.01:1:1: ...".
TEST_F(CliTest, SetErrorHasNoLineNumber) {
  const fs::path f = Write(kBase);
  const CliResult r = Run(f, {"--set", "simulation.dt=-0.01"});
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "--set simulation.dt=-0.01: simulation.dt: ")) << r.Describe();
  EXPECT_FALSE(Contains(r.err, "--set simulation.dt=-0.01:1:1")) << r.Describe();
}

// Regression: a --set value rejected by a library check (trajectory, controller) must name the
// --set, else the message points at a line that holds another value. The library names the field
// (Error::key), so the message is located at the key the --set assigned.
TEST_F(CliTest, SetRejectedByALibraryCheckIsNamed) {
  ExpectRunRejected(kBase,
                    {"--set reference.trajectory.radius=-1", 0, "reference.trajectory.radius",
                     {"radius must be > 0"}},
                    {"--set", "reference.trajectory.radius=-1"});
}

TEST_F(CliTest, SetOnAMissingListElement) {
  ExpectRunRejected(kBase, {"", 0, "--set controllers[5].kp=[1,1,1,1,1,1]", {"'controllers[5]' is not an existing list element"}},
                    {"--set", "controllers[5].kp=[1,1,1,1,1,1]"});
}

TEST_F(CliTest, SetOfAnUnknownKeyIsAnUnknownKey) {
  ExpectRunRejected(kBase, {"--set simulation.dtx=1", 0, "simulation.dtx", {"unknown key 'dtx'"}},
                    {"--set", "simulation.dtx=1"});
}

TEST_F(CliTest, UnknownControllerName) {
  ExpectRunRejected(kBase, {"<scenario>", 0, "--controller lqr", {"no such controller", "pid, ct"}},
                    {"--controller", "lqr"});
}

// Regression: a controller name is a folder name of `compare`; ".." used to make compare write
// that run's log.csv and metrics.json outside the --out folder (exit 0).
TEST_F(CliTest, ControllerNameThatIsNotAPlainFolderNameIsRejected) {
  for (const std::string name : {"..", "."}) {
    SCOPED_TRACE("controller name " + name);
    const std::string text = Edit(kBase, {{"  - name: ct\n", "  - name: \"" + name + "\"\n"}});
    const fs::path f = Write(text);
    ExpectBadInput(RunCli({"compare", f.string(), "--out", Out().string(), "--no-plots", "-q"}),
                   {f.string(), LineOf(text, "  - name: \"" + name + "\""), "controllers[1].name", {"name"}}, OutRoot());
  }
}

// Regression: "plots" used to put a run into the overlay plot folder, "metrics.json" to fail
// after every simulation with an I/O error (having created the --out parent).
TEST_F(CliTest, ControllerNameThatCollidesWithCompareOutputsIsRejected) {
  for (const std::string name : {"plots", "metrics.json"}) {
    SCOPED_TRACE("controller name " + name);
    const std::string text = Edit(kBase, {{"  - name: ct\n", "  - name: " + name + "\n"}});
    const fs::path f = Write(text);
    ExpectBadInput(RunCli({"compare", f.string(), "--out", Out().string(), "-q"}),
                   {f.string(), LineOf(text, "  - name: " + name), "controllers[1].name", {name}}, OutRoot());
  }
}

// Regression (data loss): `--out .` used to delete every file of the working directory, the
// scenario included, and `--out <the scenario's folder>` to replace it.
TEST_F(CliTest, OutputFolderNeverDeletesTheInputs) {
  {
    SCOPED_TRACE("--out .");
    const fs::path work = dir_ / "work_dot";
    WriteFile(work / "scenario.yaml", kBase);
    WriteFile(work / "notes.txt", "user data");
    CliOptions o;
    o.cwd = work;
    const CliResult r = RunCli({"run", "scenario.yaml", "--out", ".", "--no-plots", "-q"}, o);
    EXPECT_EQ(r.exit_code, 2) << r.Describe();
    EXPECT_TRUE(fs::exists(work / "scenario.yaml")) << r.Describe();
    EXPECT_TRUE(fs::exists(work / "notes.txt")) << r.Describe();
  }
  {
    SCOPED_TRACE("--out <scenario folder>");
    const fs::path work = dir_ / "work_self";
    WriteFile(work / "scenario.yaml", kBase);
    WriteFile(work / "notes.txt", "user data");
    const CliResult r = RunCli({"run", (work / "scenario.yaml").string(), "--out", work.string(), "--no-plots", "-q"});
    EXPECT_EQ(r.exit_code, 2) << r.Describe();
    EXPECT_TRUE(Contains(r.err, "--out")) << r.Describe();
    EXPECT_TRUE(fs::exists(work / "scenario.yaml")) << r.Describe();
    EXPECT_TRUE(fs::exists(work / "notes.txt")) << r.Describe();
  }
}

// BUG (data loss): run from inside an earlier result folder with `--out .`, e.g.
//   cd out/run1 && uvtrack run resolved_scenario.yaml --out .
// The folder holds resolved_scenario.yaml, so it may be replaced. From the path "<cwd>/."
// Staging takes the parent "<cwd>" and the file name ".", so the staging folder
// "<cwd>/..partial-<pid>" lies INSIDE the folder to be replaced; Commit's
// fs::remove_all("<cwd>/.") deletes the earlier result and the new one, and fs::rename fails
// ("Device or resource busy"): exit 2, the earlier result (log.csv, metrics.json,
// resolved_scenario.yaml) is gone and nothing is written. Suggested fix (src/scenario/runner.cpp, Staging constructor): normalise
// the path first, out_ = fs::absolute(out).lexically_normal() with a trailing "." or empty
// filename removed (or fs::weakly_canonical), so that "." means the folder by its name; or refuse
// an --out that is the working directory or one of its ancestors.
// Regression: `--out .` inside a result folder used to delete the folder it ran in.
TEST_F(CliTest, OutputDotInsideAResultFolderKeepsAResult) {
  const fs::path result = dir_ / "result";
  ASSERT_EQ(RunCli({"run", Write(kBase).string(), "--out", result.string(), "--no-plots", "-q"}).exit_code, 0);
  CliOptions o;
  o.cwd = result;
  const CliResult r = RunCli({"run", "resolved_scenario.yaml", "--out", ".", "--no-plots", "-q"}, o);
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << r.Describe();
  // Replaced by the new result (exit 0) or left alone (exit 2), never emptied.
  for (const char* f : {"log.csv", "metrics.json", "resolved_scenario.yaml"}) {
    EXPECT_TRUE(fs::exists(result / f)) << f << "\n" << r.Describe();
  }
}

TEST_F(CliTest, MissingScenarioFile) {
  const fs::path missing = dir_ / "scenarios" / "nope.yaml";
  ExpectBadInput(Run(missing), {missing.string(), 0, "", {"does not exist"}}, OutRoot());
}

TEST_F(CliTest, BadInputLeavesAnExistingOutputFolderUntouched) {
  WriteFile(Out() / "marker.txt", "previous results");
  const fs::path f = Write(Edit(kBase, {{"  dt: 0.01", "  dt: 0"}}));
  const CliResult r = Run(f);
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_EQ(ListDir(OutRoot(), true), (std::vector<std::string>{"results", "results/run", "results/run/marker.txt"}));
  EXPECT_EQ(ReadFile(Out() / "marker.txt"), "previous results");
}

TEST_F(CliTest, CompareAndValidateRejectBadInputWithoutOutput) {
  const std::string text = Edit(kBase, {{"  dt: 0.01", "  dt: 0"}});
  const fs::path f = Write(text);
  const Expected e{f.string(), LineOf(text, "  dt: 0\n"), "simulation.dt", {"dt must be > 0 s"}};
  {
    SCOPED_TRACE("compare");
    ExpectBadInput(RunCli({"compare", f.string(), "--out", Out().string(), "--no-plots", "-q"}), e, OutRoot());
  }
  {
    SCOPED_TRACE("validate");
    ExpectBadInput(RunCli({"validate", f.string()}), e, OutRoot());
  }
}

// =============================================================================================
// Good paths
// =============================================================================================

/// Last value of column `name` of a log.csv.
double LastValue(const fs::path& csv, const std::string& name) {
  const sim::Log log = output::ReadLogCsv(csv);
  const auto& c = log.column(name);
  if (c.empty()) throw std::runtime_error("empty log " + csv.string());
  return c.back();
}

TEST_F(CliTest, RunWritesLogMetricsAndResolvedScenario) {
  const fs::path f = Write(kBase);
  const CliResult r = Run(f);
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_TRUE(Contains(r.out, "results written to")) << r.Describe();
  EXPECT_TRUE(Contains(r.out, "reached_end")) << r.Describe();
  EXPECT_EQ(ListDir(Out()), (std::vector<std::string>{"log.csv", "metrics.json", "resolved_scenario.yaml"}));
  // No staging folder left next to the result.
  EXPECT_EQ(ListDir(Out().parent_path()), (std::vector<std::string>{"run"}));

  const std::string csv = ReadFile(Out() / "log.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("t,x,y,z,phi,theta,psi,", 0), 0u) << header;
  for (const char* c : {",u,v,w,p,q,r,", ",ref.x,", ",err.pos,", ",tau.X,tau.Y,tau.Z,tau.K,tau.M,tau.N,", ",tau_cmd.X,"}) {
    EXPECT_TRUE(Contains(header, c)) << c << " missing in " << header;
  }
  EXPECT_FALSE(Contains(header, "compute_ns")) << "log.csv holds only deterministic columns";
  // Logged at the control period 0.02 s over 3 s: t = 0, 0.02, ..., 3 (151 rows).
  const sim::Log log = output::ReadLogCsv(Out() / "log.csv");
  EXPECT_EQ(log.rows(), 151u);
  EXPECT_DOUBLE_EQ(LastValue(Out() / "log.csv", "t"), 3.0);

  const std::string metrics = ReadFile(Out() / "metrics.json");
  EXPECT_TRUE(Contains(metrics, "\"status\": \"reached_end\"")) << metrics;
  EXPECT_TRUE(Contains(metrics, "\"controller\": \"pid\"")) << metrics;
  EXPECT_TRUE(Contains(metrics, "\"pos_rmse\"")) << metrics;
  const std::string resolved = ReadFile(Out() / "resolved_scenario.yaml");
  EXPECT_TRUE(Contains(resolved, "name: cli_test\n")) << resolved;
  EXPECT_TRUE(Contains(resolved, "  name: bluerov2_heavy\n")) << "vehicle inlined\n" << resolved;
}

TEST_F(CliTest, RunWritesPlots) {
  if (!output::GnuplotAvailable()) GTEST_SKIP() << "gnuplot with pngcairo and svg is not available";
  // Still water: every figure but `current` (the BlueROV2's thrusters give `actuators`).
  CliResult r = RunCli({"run", Write(kBase).string(), "--out", Out().string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_TRUE(fs::exists(Out() / "plots" / "actuators.png"));
  EXPECT_FALSE(fs::exists(Out() / "plots" / "current.png")) << "a zero current is not drawn";
  // With a current: every figure.
  r = RunCli({"run", Write(kBase + kRandomCurrent).string(), "--out", Out().string(), "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  for (const auto fig : output::AllFigures()) {
    const std::string name(output::ToString(fig));
    SCOPED_TRACE(name);
    const fs::path png = Out() / "plots" / (name + ".png");
    const fs::path svg = Out() / "plots" / (name + ".svg");
    ASSERT_TRUE(fs::exists(png)) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_EQ(ReadFile(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_TRUE(Contains(ReadFile(svg), "<svg"));
  }
}

TEST_F(CliTest, CompareWritesPerControllerFoldersAndPrintsTheTable) {
  const fs::path f = Write(kBase);
  const CliResult r = RunCli({"compare", f.string(), "--out", Out().string(), "--no-plots", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  const std::string first_line = r.out.substr(0, r.out.find('\n'));
  EXPECT_TRUE(Contains(first_line, "metric")) << r.out;
  EXPECT_TRUE(Contains(first_line, "pid")) << r.out;
  EXPECT_TRUE(Contains(first_line, " ct")) << r.out;
  EXPECT_TRUE(Contains(r.out, "pos_rmse")) << r.out;
  EXPECT_EQ(ListDir(Out(), true),
            (std::vector<std::string>{"ct", "ct/log.csv", "ct/metrics.json", "metrics.json", "metrics.md", "pid",
                                      "pid/log.csv", "pid/metrics.json", "report.html", "resolved_scenario.yaml"}));
  const std::string all = ReadFile(Out() / "metrics.json");
  EXPECT_TRUE(Contains(all, "\"controller\": \"pid\"")) << all;
  EXPECT_TRUE(Contains(all, "\"controller\": \"ct\"")) << all;
  EXPECT_TRUE(Contains(ReadFile(Out() / "ct" / "metrics.json"), "\"type\": \"computed_torque\""));
  // Identical conditions: compare's pid run is the same run as `run --controller pid`.
  const fs::path single = dir_ / "single";
  ASSERT_EQ(RunCli({"run", f.string(), "--controller", "pid", "--out", single.string(), "--no-plots", "-q"}).exit_code, 0);
  EXPECT_EQ(ReadFile(Out() / "pid" / "log.csv"), ReadFile(single / "log.csv"));
  const fs::path single_ct = dir_ / "single_ct";
  ASSERT_EQ(RunCli({"run", f.string(), "--controller", "ct", "--out", single_ct.string(), "--no-plots", "-q"}).exit_code, 0);
  EXPECT_EQ(ReadFile(Out() / "ct" / "log.csv"), ReadFile(single_ct / "log.csv"));
}

TEST_F(CliTest, SameScenarioAndSeedGiveABitIdenticalLog) {
  // Random plant perturbation and a random (Gauss-Markov) current: both seeded by the scenario.
  const fs::path f = Write(kBase + kPerturbation + kRandomCurrent);
  const fs::path a = dir_ / "a", b = dir_ / "b";
  ASSERT_EQ(RunCli({"run", f.string(), "--out", a.string(), "--no-plots", "-q"}).exit_code, 0);
  ASSERT_EQ(RunCli({"run", f.string(), "--out", b.string(), "--no-plots", "-q"}).exit_code, 0);
  const std::string la = ReadFile(a / "log.csv");
  EXPECT_GT(la.size(), 1000u);
  EXPECT_TRUE(la == ReadFile(b / "log.csv")) << "log.csv differs between two runs of the same scenario and seed";
  EXPECT_EQ(ReadFile(a / "resolved_scenario.yaml"), ReadFile(b / "resolved_scenario.yaml"));
}

TEST_F(CliTest, DifferentSeedChangesThePerturbedPlantAndTheLog) {
  const fs::path f = Write(kBase + kPerturbation);
  const fs::path a = dir_ / "a", b = dir_ / "b";
  ASSERT_EQ(RunCli({"run", f.string(), "--out", a.string(), "--no-plots", "-q"}).exit_code, 0);
  ASSERT_EQ(RunCli({"run", f.string(), "--out", b.string(), "--no-plots", "-q", "--set", "seed=4"}).exit_code, 0);
  EXPECT_NE(ReadFile(a / "log.csv"), ReadFile(b / "log.csv"));
  // Control: without any random process the seed has nothing to change.
  const fs::path g = Write(kBase, "plain.yaml");
  const fs::path c = dir_ / "c", d = dir_ / "d";
  ASSERT_EQ(RunCli({"run", g.string(), "--out", c.string(), "--no-plots", "-q"}).exit_code, 0);
  ASSERT_EQ(RunCli({"run", g.string(), "--out", d.string(), "--no-plots", "-q", "--set", "seed=4"}).exit_code, 0);
  EXPECT_TRUE(ReadFile(c / "log.csv") == ReadFile(d / "log.csv"));
}

TEST_F(CliTest, SetDurationTakesEffectAndIsResolved) {
  const fs::path f = Write(kBase);
  const CliResult r = Run(f, {"--set", "simulation.duration=5"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_DOUBLE_EQ(LastValue(Out() / "log.csv", "t"), 5.0);
  const std::string resolved = ReadFile(Out() / "resolved_scenario.yaml");
  const auto sim = resolved.find("\nsimulation:\n");
  ASSERT_NE(sim, std::string::npos) << resolved;
  const std::string section = resolved.substr(sim, resolved.find("\ninitial_state:", sim) - sim);
  EXPECT_TRUE(Contains(section, "\n  duration: 5\n")) << section;
}

TEST_F(CliTest, ResolvedScenarioRunsAgainToTheIdenticalLog) {
  const fs::path f = Write(kBase + kPerturbation + kRandomCurrent);
  const fs::path a = dir_ / "a", b = dir_ / "b";
  ASSERT_EQ(RunCli({"run", f.string(), "--out", a.string(), "--no-plots", "-q"}).exit_code, 0);
  const CliResult r = RunCli({"run", (a / "resolved_scenario.yaml").string(), "--out", b.string(), "--no-plots", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_TRUE(ReadFile(a / "log.csv") == ReadFile(b / "log.csv"));
  // Resolving is idempotent.
  EXPECT_EQ(ReadFile(a / "resolved_scenario.yaml"), ReadFile(b / "resolved_scenario.yaml"));
}

// Regression: a relative `nominal_vehicle` used to be copied verbatim into
// resolved_scenario.yaml and then resolved against the output folder.
TEST_F(CliTest, ResolvedScenarioWithRelativeNominalVehicleRunsAgain) {
  Write(VehicleText("rov_nominal"), "rov_nominal.yaml");
  const fs::path f = Write(Edit(kBase, {{"    kd: [2, 2, 2, 4, 4, 4]\n",
                                         "    kd: [2, 2, 2, 4, 4, 4]\n    nominal_vehicle: ./rov_nominal.yaml\n"}}));
  const fs::path a = dir_ / "a", b = dir_ / "b";
  const CliResult r1 = RunCli({"run", f.string(), "--controller", "ct", "--out", a.string(), "--no-plots", "-q"});
  ASSERT_EQ(r1.exit_code, 0) << r1.Describe();
  const CliResult r2 =
      RunCli({"run", (a / "resolved_scenario.yaml").string(), "--controller", "ct", "--out", b.string(), "--no-plots", "-q"});
  ASSERT_EQ(r2.exit_code, 0) << r2.Describe();
  EXPECT_TRUE(ReadFile(a / "log.csv") == ReadFile(b / "log.csv"));
}

TEST_F(CliTest, ValidatePrintsTheResolvedScenario) {
  const fs::path f = Write(kBase + kPerturbation);
  const CliResult v = RunCli({"validate", f.string()});
  ASSERT_EQ(v.exit_code, 0) << v.Describe();
  // The effective settings are echoed on stderr (design guide §10), the YAML alone on stdout.
  EXPECT_TRUE(Contains(v.err, "plant perturbation: +-20 % on mass, added_mass")) << v.Describe();
  EXPECT_TRUE(Contains(v.err, "current: none")) << v.Describe();
  EXPECT_TRUE(Contains(v.out, "name: cli_test\n")) << v.out;
  EXPECT_TRUE(Contains(v.out, "  log_period: 0.02\n")) << "defaults filled in\n" << v.out;
  // It is exactly what `run` writes as resolved_scenario.yaml ...
  ASSERT_EQ(Run(f).exit_code, 0);
  EXPECT_EQ(v.out, ReadFile(Out() / "resolved_scenario.yaml"));
  // ... and validates itself.
  const fs::path again = Write(v.out, "resolved.yaml");
  const CliResult v2 = RunCli({"validate", again.string(), "-q"});
  EXPECT_EQ(v2.exit_code, 0) << v2.Describe();
  EXPECT_EQ(v2.out, v.out);
  EXPECT_TRUE(v2.err.empty()) << "-q prints nothing on stderr\n" << v2.Describe();
}

// Issue 14 item 9: 90 "rad" is accepted (valid input) but warned about at its location.
TEST_F(CliTest, AnAngleAboveTwoPiIsWarnedAboutWithItsLocation) {
  const fs::path f = Write(kBase + "initial_state: {position: [0, 0, 1], attitude: [0, 0, 90]}\n");
  const CliResult v = RunCli({"validate", f.string(), "-q"});
  ASSERT_EQ(v.exit_code, 0) << v.Describe();
  EXPECT_TRUE(Contains(v.err, "warning: ")) << v.Describe();
  EXPECT_TRUE(Contains(v.err, "initial_state.attitude: yaw = 90 rad is more than 2 pi (5156.62 deg)")) << v.Describe();
  EXPECT_TRUE(Contains(v.err, f.filename().string() + ":")) << "names the file\n" << v.Describe();
  const CliResult ok = RunCli({"validate", Write(kBase + "initial_state: {attitude: [0, 0, 3]}\n", "ok.yaml").string(), "-q"});
  EXPECT_FALSE(Contains(ok.err, "warning")) << ok.Describe();
  // A trajectory that defines the attitude (constant, straight_line) is checked the same way.
  const fs::path g = Write(Edit(kBase, {{"    type: helix\n    centre: [0, 0, 1]\n    radius: 2.0\n    omega: 0.1\n",
                                         "    type: constant\n    position: [0, 0, 1]\n    attitude: [0, 0, -12]\n"}}),
                           "traj.yaml");
  const CliResult t = RunCli({"validate", g.string(), "-q"});
  ASSERT_EQ(t.exit_code, 0) << t.Describe();
  EXPECT_TRUE(Contains(t.err, "reference.trajectory.attitude: yaw = -12 rad is more than 2 pi")) << t.Describe();
}

TEST_F(CliTest, ListVehiclesListsEveryShippedVehicle) {
  const CliResult r = RunCli({"list", "vehicles"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  const auto shipped = ShippedVehicles();
  ASSERT_GE(shipped.size(), 1u);
  for (const auto& v : shipped) EXPECT_TRUE(Contains("\n" + r.out, "\n" + v + " ")) << v << "\n" << r.out;
  EXPECT_EQ(static_cast<std::size_t>(std::count(r.out.begin(), r.out.end(), '\n')), shipped.size()) << r.out;
}

TEST_F(CliTest, DataDirEnvironmentVariableIsSearchedFirst) {
  // UVTRACK_DATA_DIR/vehicles holds one vehicle: the first search directory that has vehicles wins.
  WriteFile(dir_ / "data" / "vehicles" / "my_rov.yaml", VehicleText("my_rov"));
  CliOptions o;
  o.env["UVTRACK_DATA_DIR"] = (dir_ / "data").string();
  const CliResult l = RunCli({"list", "vehicles"}, o);
  ASSERT_EQ(l.exit_code, 0) << l.Describe();
  EXPECT_EQ(l.out.substr(0, 7), "my_rov ") << l.out;
  EXPECT_EQ(std::count(l.out.begin(), l.out.end(), '\n'), 1) << l.out;
  // Names are still resolved in the later directories (the source tree's vehicles).
  const fs::path f = Write(Edit(kBase, {{"vehicle: bluerov2_heavy", "vehicle: my_rov"}}));
  const CliResult v = RunCli({"validate", f.string(), "-q"}, o);
  EXPECT_EQ(v.exit_code, 0) << v.Describe();
  const CliResult s = RunCli({"validate", Write(kBase, "shipped.yaml").string(), "-q"}, o);
  EXPECT_EQ(s.exit_code, 0) << s.Describe();
}

TEST_F(CliTest, ListControllersAndTrajectories) {
  const CliResult c = RunCli({"list", "controllers"});
  ASSERT_EQ(c.exit_code, 0) << c.Describe();
  for (const char* t : {"pid", "computed_torque", "torpedo_autopilot"}) {
    EXPECT_TRUE(Contains("\n" + c.out, std::string("\n") + t + " ")) << t << "\n" << c.out;
  }
  const CliResult t = RunCli({"list", "trajectories"});
  ASSERT_EQ(t.exit_code, 0) << t.Describe();
  for (const char* n : {"sum_of_sinusoids", "helix", "cosine_path", "straight_line", "constant"}) {
    EXPECT_TRUE(Contains("\n" + t.out, std::string("\n") + n + " ")) << n << "\n" << t.out;
  }
  const CliResult bad = RunCli({"list", "boats"});
  EXPECT_EQ(bad.exit_code, 2) << bad.Describe();
  EXPECT_TRUE(Contains(bad.err, "boats")) << bad.Describe();
}

TEST_F(CliTest, ShowVehiclePrintsTheMassMatrixAndTheProvenance) {
  const CliResult r = RunCli({"show", "vehicle", "bluerov2_heavy"});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  const auto m = r.out.find("M = M_RB + M_A:\n");
  ASSERT_NE(m, std::string::npos) << r.out;
  // Diagonal of M = M_RB + M_A from vehicles/bluerov2_heavy.yaml (body origin at the CG, so M is
  // diagonal): m + X_udot = 13.5 + 6.36, 13.5 + 7.12, 13.5 + 18.68; I + K_pdot ... = 0.26 + 0.189,
  // 0.23 + 0.135, 0.37 + 0.222.
  const std::string block = r.out.substr(m, r.out.find("\n\n", m) - m);
  for (const char* d : {"19.86", "20.62", "32.18", "0.449", "0.365", "0.592"}) {
    EXPECT_TRUE(Contains(block, d)) << d << "\n" << block;
  }
  // The provenance table lists every provenance key of the file.
  const std::string file = ReadFile(SourceDir() / "vehicles" / "bluerov2_heavy.yaml");
  const auto prov = r.out.find("\nprovenance:\n");
  ASSERT_NE(prov, std::string::npos) << r.out;
  const std::string table = r.out.substr(prov);
  int keys = 0;
  for (auto pos = file.find("\nprovenance:\n"); pos != std::string::npos;) {
    pos = file.find('\n', pos + 1);
    if (pos == std::string::npos || file.compare(pos + 1, 2, "  ") != 0) break;
    const auto colon = file.find(':', pos + 3);
    const std::string key = file.substr(pos + 3, colon - pos - 3);
    EXPECT_TRUE(Contains(table, "  " + key + " ")) << key << "\n" << table;
    ++keys;
  }
  EXPECT_GE(keys, 10);
  const CliResult bad = RunCli({"show", "vehicle", "no_such_rov"});
  EXPECT_EQ(bad.exit_code, 2) << bad.Describe();
  EXPECT_TRUE(Contains(bad.err, "unknown vehicle 'no_such_rov'")) << bad.Describe();
  EXPECT_TRUE(Contains(bad.err, "bluerov2_heavy")) << bad.Describe();
}

TEST_F(CliTest, HelpOnEveryCommandExitsZero) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--help"}, {"run", "--help"}, {"compare", "--help"},
                                             {"validate", "--help"}, {"list", "--help"}, {"show", "--help"}}) {
    const CliResult r = RunCli(args);
    SCOPED_TRACE(args.front());
    EXPECT_EQ(r.exit_code, 0) << r.Describe();
    EXPECT_TRUE(Contains(r.out, "Usage:")) << r.Describe();
  }
  const CliResult none = RunCli({});
  EXPECT_EQ(none.exit_code, 2) << "no command is bad input\n" << none.Describe();
}

// =============================================================================================
// A diverging run: exit 3, results written
// =============================================================================================

// Derivative gain 5000 with a 0.05 s zero-order-hold period on unlimited generalized force: per
// sample the D term changes a body velocity by about -(kd T / m) times itself, with kd T / m =
// 5000 * 0.05 / 19.86 = 12.6 in surge (larger in the lighter DOFs, e.g. 557 in roll with
// m = 0.449 kg m^2). |1 - kd T / m| > 1: every sample multiplies the velocity error by more than
// 10, so the run leaves the default divergence bounds (50 m/s, 50 rad/s) within a few samples.
std::string DivergingScenario() {
  return Edit(kBase, {{"    kp: [60, 60, 60, 20, 20, 20]\n    ki: [6, 6, 6, 2, 2, 2]\n    kd: [80, 80, 80, 8, 8, 8]\n",
                  "    kp: [1, 1, 1, 1, 1, 1]\n    kd: [5000, 5000, 5000, 5000, 5000, 5000]\n"},
                 {"  control_period: 0.02", "  control_period: 0.05"}}) +
         "actuation: {type: generalized_force}\n";
}

TEST_F(CliTest, DivergingRunExitsThreeAndWritesItsResults) {
  const fs::path f = Write(DivergingScenario());
  const CliResult r = RunCli({"run", f.string(), "--controller", "pid", "--out", Out().string(), "--no-plots"});
  EXPECT_EQ(r.exit_code, 3) << r.Describe();
  // The unstable loop is caught by the default speed/rate bounds: status bound_reached, and the
  // reason names the key (issue 14 item 12).
  EXPECT_TRUE(Contains(r.err, "run 'pid' bound_reached: ")) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "simulation.max_")) << r.Describe();
  EXPECT_TRUE(Contains(r.out, "bound_reached")) << "the metrics table shows the status\n" << r.Describe();
  ASSERT_EQ(ListDir(Out()), (std::vector<std::string>{"log.csv", "metrics.json", "resolved_scenario.yaml"}));
  const sim::Log log = output::ReadLogCsv(Out() / "log.csv");
  ASSERT_GE(log.rows(), 2u);
  const double t_last = log.column("t").back();
  EXPECT_GT(t_last, 0.0);
  EXPECT_LT(t_last, 3.0) << "the log stops at the divergence";
  const std::string metrics = ReadFile(Out() / "metrics.json");
  EXPECT_TRUE(Contains(metrics, "\"status\": \"bound_reached\"")) << metrics;
  EXPECT_TRUE(Contains(metrics, "\"reason\": ")) << metrics;
}

// The same through a max_speed bound: a 2 m/s straight-line reference with max_speed 0.3 m/s
// (BlueROV2 thrusters reach it in well under a second); in compare both runs are written.
TEST_F(CliTest, CompareWithExceededSpeedBoundExitsThreeAndWritesEveryRun) {
  const fs::path f = Write(Edit(kBase, {{"    type: helix\n    centre: [0, 0, 1]\n    radius: 2.0\n    omega: 0.1\n",
                                         "    type: straight_line\n    velocity: [2.0, 0, 0]\n"},
                                        {"  duration: 3.0\n", "  duration: 3.0\n  max_speed: 0.3\n"}}));
  const CliResult r = RunCli({"compare", f.string(), "--out", Out().string(), "--no-plots", "-q"});
  EXPECT_EQ(r.exit_code, 3) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "max_speed")) << r.Describe();
  for (const char* c : {"pid", "ct"}) {
    SCOPED_TRACE(c);
    EXPECT_TRUE(fs::exists(Out() / c / "log.csv"));
    EXPECT_LT(LastValue(Out() / c / "log.csv", "t"), 3.0);
    EXPECT_TRUE(Contains(ReadFile(Out() / c / "metrics.json"), "\"status\": \"bound_reached\""));
  }
  EXPECT_TRUE(fs::exists(Out() / "resolved_scenario.yaml"));
}

// Issue 14 item 11: Ctrl-C or SIGTERM while working leaves nothing behind: no result folder, no
// ".NAME.partial-PID" staging folder; the exit code is 128 + the signal and stderr says so. The
// study takes tens of seconds; the signal comes after 2 s.
TEST_F(CliTest, InterruptedRunLeavesNoPartialFolder) {
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    const fs::path out = Out() / ("interrupted_" + std::to_string(sig));
    CliOptions o;
    o.signal_after_seconds = 2.0;
    o.signal_number = sig;
    const CliResult r = RunCli({"reproduce", "state-transform-mpc", "--out", out.string(), "--no-plots", "-q"}, o);
    EXPECT_EQ(r.exit_code, 128 + sig) << r.Describe();
    EXPECT_FALSE(r.signaled) << "the handler exits, not the signal\n" << r.Describe();
    EXPECT_TRUE(Contains(r.err, "interrupted by signal")) << r.Describe();
    EXPECT_TRUE(Contains(r.err, "nothing was written")) << r.Describe();
    EXPECT_FALSE(fs::exists(out));
    for (const auto& name : ListDir(Out())) EXPECT_EQ(name.find(".partial-"), std::string::npos) << name;
  }
}

// Issue 14 item 10: a figure left truncated (as on a full disk, where gnuplot may still exit 0) is
// a failure to write the results, never "exit 0 with a missing or truncated file": the command
// exits non-zero, names the file, and removes its staging folder. A fake gnuplot on PATH writes
// every image it is asked for cut off after 5 bytes.
TEST_F(CliTest, ATruncatedFigureFailsTheCommandAndLeavesNothing) {
  testing::TempDir bin("uvtrack_fake_gnuplot");
  const fs::path fake = bin / "gnuplot";
  WriteFile(fake,
            "#!/bin/sh\n"
            "[ \"$2\" = \"-e\" ] && exit 0\n"
            "for f in $(sed -n \"s/^ *set output '\\(.*\\)'$/\\1/p\" \"$2\"); do printf '<svg>' > \"$f\"; done\n"
            "exit 0\n");
  fs::permissions(fake, fs::perms::owner_all);
  CliOptions o;
  o.env["PATH"] = bin.path().string() + ":" + std::string(std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin");
  const fs::path f = Write(kBase);
  const fs::path out = Out() / "truncated";
  const CliResult r = RunCli({"compare", f.string(), "--out", out.string(), "-q"}, o);
  EXPECT_NE(r.exit_code, 0) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "did not write")) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "completely")) << r.Describe();
  EXPECT_FALSE(fs::exists(out)) << r.Describe();
  for (const auto& name : ListDir(Out())) EXPECT_EQ(name.find(".partial-"), std::string::npos) << name;
}

// Issue 14 item 5: the log is streamed to disk, so memory does not grow with the duration. The
// default scenario for 2000 s logged at every plant step is 200 001 rows; held in memory (as
// before) its log alone was about 190 MB. The metrics.json `resources` block reports the peak.
TEST_F(CliTest, LongRunsStreamTheLogWithBoundedMemory) {
  CliOptions o;
  o.timeout_seconds = 600;
  const CliResult r = RunCli({"run", (SourceDir() / "scenarios" / "default.yaml").string(), "--set",
                              "simulation.duration=2000", "--set", "simulation.log_period=0.01", "--out",
                              Out().string(), "--no-plots"},
                             o);
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "peak memory ")) << r.Describe();
  const std::string metrics = ReadFile(Out() / "metrics.json");
  const auto at = metrics.find("\"peak_rss_mib\": ");
  ASSERT_NE(at, std::string::npos) << metrics;
  const double peak = std::stod(metrics.substr(at + 16));
  EXPECT_GT(peak, 1.0);
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer (`make test-sanitize`, which builds this CLI too) the resident memory
  // includes ASan's shadow memory and its quarantine of freed blocks (256 MB by default; 399 MiB
  // peak measured there): the bound is the normal build's, checked there.
  std::cout << "[ note     ] peak " << peak << " MiB under AddressSanitizer, bound not checked\n";
#else
  EXPECT_LT(peak, 100.0) << "the whole log would be ~190 MB";
#endif
  EXPECT_EQ(LastValue(Out() / "log.csv", "t"), 2000.0);
  EXPECT_GT(fs::file_size(Out() / "log.csv"), 100'000'000u);
}

// A run whose log.csv cannot fit on the output's file system stops at once with exit 2 and the
// keys to change, leaving nothing behind (4.99e6 s logged every 0.01 s: ~500 million rows).
TEST_F(CliTest, ALogThatCannotFitOnTheDiskIsRefusedAtTheStart) {
  const CliResult r = RunCli({"run", (SourceDir() / "scenarios" / "default.yaml").string(), "--set",
                              "simulation.duration=4.99e6", "--set", "simulation.log_period=0.01", "--out",
                              Out().string(), "--no-plots", "-q"});
  EXPECT_EQ(r.exit_code, 2) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "log.csv would need about")) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "simulation.log_period")) << r.Describe();
  EXPECT_FALSE(fs::exists(Out()));
  for (const auto& name : ListDir(Out().parent_path())) {
    EXPECT_EQ(name.find(".partial"), std::string::npos) << "staging folder left behind: " << name;
  }
}



// `uvtrack tune` (issue 10): a short tuning writes the tuned scenario (which loads and runs as is
// and reproduces the reported objective), the history, tune.json and tune.md; bad input exits 2
// with nothing written.
TEST_F(CliTest, TuneWritesATunedScenarioThatRunsAsIs) {
  const std::string scenario = (SourceDir() / "scenarios" / "default.yaml").string();
  const CliResult r = RunCli({"tune", scenario, "--set", "simulation.duration=80", "--params",
                              "controllers[0].kp[0]=1:200,controllers[0].kd[0]=1:300", "--max-iterations", "5",
                              "--out", Out().string()});
  ASSERT_EQ(r.exit_code, 0) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "iteration 1 of at most 5: objective ")) << "progress on stderr\n" << r.Describe();
  EXPECT_TRUE(Contains(r.err, "(0 infeasible)")) << r.Describe();
  EXPECT_TRUE(Contains(r.err, "ETA at most ")) << r.Describe();
  for (const char* f : {"tuned_scenario.yaml", "history.csv", "tune.json", "tune.md", "history.png", "history.svg"}) {
    EXPECT_TRUE(fs::exists(Out() / f)) << f;
  }
  const std::string j = ReadFile(Out() / "tune.json");
  const auto at = j.find("\"objective_tuned\": ");
  ASSERT_NE(at, std::string::npos) << j;
  const double tuned = std::stod(j.substr(at + 19));
  // The tuned scenario runs as is; its pos_rmse (the default objective, one realisation) is the
  // reported tuned objective.
  const fs::path run_out = Out().parent_path() / "tuned_run";
  const CliResult run = RunCli({"run", (Out() / "tuned_scenario.yaml").string(), "--out", run_out.string(), "--no-plots", "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.Describe();
  const std::string m = ReadFile(run_out / "metrics.json");
  const auto pr = m.find("\"value\": ", m.find("\"pos_rmse\": {"));
  ASSERT_NE(pr, std::string::npos) << m;
  EXPECT_NEAR(std::stod(m.substr(pr + 9)), tuned, 1e-9 * tuned);
  EXPECT_TRUE(Contains(ReadFile(Out() / "history.csv"), "iteration,evaluations,objective,best,\"controllers[0].kp[0]\""));
}

TEST_F(CliTest, TuneRefusesBadInputWritingNothing) {
  const std::string scenario = (SourceDir() / "scenarios" / "default.yaml").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--params", "controllers[0].kp[0]=5:1"}, "must be less than the upper bound"},
      {{"--params", "controllers[0].kp[0]"}, "give the bounds as"},
      {{"--params", "controllers[0].kq=1:5"}, "no numeric field of this name"},
      {{"--params", "controllers[0].type=1:5"}, "no numeric field of this name"},
      {{"--params", "controllers[0].kp[0]=70:90"}, "outside the bounds"},
      {{"--params", "controllers[0].kp[0]=1:100", "--objective", "pos_rmsx=1"}, "unknown metric 'pos_rmsx'"},
      {{"--params", "controllers[0].kp[0]=1:100", "--controller", "nope"}, "no such controller"},
      {{"--params", "controllers[0].kp[0]=1:100", "--set", "simulation.max_speed=0.001"},
       "needs a starting point that reaches the end"},
  };
  for (const auto& [extra, needle] : cases) {
    std::vector<std::string> args = {"tune", scenario, "--out", Out().string(), "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << r.Describe();
    EXPECT_TRUE(Contains(r.err, needle)) << needle << "\n" << r.Describe();
    EXPECT_FALSE(fs::exists(Out())) << r.Describe();
  }
}

}  // namespace

}  // namespace uvtrack
