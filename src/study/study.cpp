#include "uvtrack/study/study.hpp"

#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "study/study_internal.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/output/html_report.hpp"
#include "uvtrack/output/json.hpp"
#include "uvtrack/output/staging.hpp"
#include "uvtrack/output/table.hpp"

namespace uvtrack::study {

namespace internal {
// One function per study (src/study/<study>.cpp).
StudyContent RunUnderactuatedNtsmc(const StudyContext& ctx);
StudyContent RunJhuAmbc(const StudyContext& ctx);
StudyContent RunAdaptiveBackstepping(const StudyContext& ctx);
StudyContent RunStateTransformMpc(const StudyContext& ctx);
StudyContent RunInnerOuterAtsmc(const StudyContext& ctx);
StudyContent RunRemus100Manoeuvres(const StudyContext& ctx);
StudyContent RunRemus100Faults(const StudyContext& ctx);
StudyContent RunRemus100RealActuators(const StudyContext& ctx);
}  // namespace internal

namespace {

namespace fs = std::filesystem;

struct Entry {
  StudyInfo info;
  std::function<internal::StudyContent(const internal::StudyContext&)> run;
};

const std::vector<Entry>& Registry() {
  static const std::vector<Entry> entries = {
      {{"underactuated-ntsmc",
        "Jiang, Guo, Yu (2018), 3-D trajectory tracking of an underactuated AUV: backstepping virtual velocities + "
        "adaptive non-singular terminal SMC (seed 003)",
        "seed 003: spiral (eq. 34) and cosine (eq. 35) cases of seed3_auv, tanh vs sign, seed sweep",
        33, 7350.0},
       internal::RunUnderactuatedNtsmc},
      {{"jhu-ambc",
        "McFarland, Whitcomb, adaptive model-based control of the JHU ROV in the presence of unmodeled thruster "
        "dynamics (seed 000)",
        "seed 000: AMBC drift with thrust reversals, two-step AMBC, AMBC vs PDC (Fig. 4), cross-validation (Fig. 5)",
        67, 302400.0},
       internal::RunJhuAmbc},
      {{"adaptive-backstepping",
        "Rezazadegan, Shojaei (2013), An adaptive control scheme for 6-DOF control of an AUV using saturation "
        "functions (seed 004)",
        "seed 004: virtual-vehicle reference (line, then helix), adaptive backstepping with tanh and projection vs without tanh",
        8, 4800.0},
       internal::RunAdaptiveBackstepping},
      {{"state-transform-mpc",
        "Hong, Yang, Li, Xu, Xia, Xu (2024), State-Transform MPC-SMC-based trajectory tracking control of a cross-rudder "
        "AUV carrying out underwater searching tasks (seed 001)",
        "seed 001: robustness (57) under (56) in two readings, transform test (58), line and sine dives (59), search "
        "(60); proposed vs MPC-SMC vs MPC, optimization time, observer bound, every QP re-solved by Ipopt and SLSQP",
        72, 3600.0},
       internal::RunStateTransformMpc},
      {{"inner-outer-atsmc",
        "Tabatabaee-Nasab, Moosavian (2024), Tracking control of underwater vehicles based on adaptive nonlinear robust "
        "inner/outer loop approach (seed 002)",
        "seed 002: SLSQP-tuned outer PID with FL, SMC and adaptive integral terminal SMC inner loops; four starts, "
        "disturbance (40) under five readings, held-out seeds",
        30, 3360.0},
       internal::RunInnerOuterAtsmc},
      {{"remus100-manoeuvres",
        "REMUS 100 manoeuvring tests on Fossen's model (PVS remus100.py) with the speed calibration of Allen, Vorus, "
        "Prestero (2000)",
        "issue 11: steady speed, turning circle, horizontal and vertical zig-zags on remus100, remus100_full and "
        "remus100_fins (propeller and fins through the allocation)",
        31, 4530.0},
       internal::RunRemus100Manoeuvres},
      {{"remus100-faults",
        "Fault injection on the REMUS 100 with propeller and fins (Fossen's reference model) and the BlueROV2 Heavy",
        "issue 11: which controllers (torpedo autopilot, seed-003 NTSMC, seed-004 adaptive backstepping) keep "
        "tracking a helix under stuck or weakened fins, a weakened propeller, a position dropout, a heading bias; a "
        "failed BlueROV2 thruster",
        30, 8400.0},
       internal::RunRemus100Faults},
      {{"remus100-real-actuators",
        "The seed-003, 004, 001 and 002 controllers on the REMUS 100 with Fossen's propeller and fins (PVS "
        "remus100.py) against the same hull with a generalized force",
        "issue 11: the papers' trajectories (seeds 003, 004 scaled to REMUS speed) and REMUS scenarios, and a "
        "lawnmower survey, on remus100, remus100_full and remus100_fins: tracking, allocation residual, saturation",
        54, 12600.0},
       internal::RunRemus100RealActuators},
  };
  return entries;
}

output::Json CheckJson(const Check& c) {
  output::Json j = output::Json::Object();
  j.Set("name", c.name);
  if (c.paper_value) {
    j.Set("paper", *c.paper_value);
  } else {
    j.Set("paper", c.paper_text);
  }
  j.Set("ours", c.ours);
  j.Set("tolerance", c.tolerance);
  j.Set("pass", c.pass);
  j.Set("unit", c.unit);
  j.Set("description", c.description);
  j.Set("paper_statement", c.paper_text);
  if (!c.note.empty()) j.Set("note", c.note);
  return j;
}

std::string ChecksTable(const std::vector<Check>& checks) {
  output::TextTable table({"check", "paper", "ours", "criterion", "result"});
  for (const auto& c : checks) {
    const std::string paper = c.paper_value ? internal::Num(*c.paper_value) + " " + c.unit + " (" + c.paper_text + ")"
                                            : c.paper_text;
    table.AddRow({"`" + c.name + "`", paper, internal::Num(c.ours) + " " + c.unit, c.tolerance,
                  c.pass ? "pass" : "**FAIL**"});
  }
  std::ostringstream os;
  os << table.Markdown() << "\n";
  for (const auto& c : checks) {
    os << "- **`" << c.name << "`** — " << c.description;
    if (!c.note.empty()) os << " " << c.note;
    os << "\n";
  }
  return os.str();
}

}  // namespace

std::size_t StudyOutcome::passed() const {
  std::size_t n = 0;
  for (const auto& c : checks) n += c.pass ? 1 : 0;
  return n;
}

const Check* StudyOutcome::Find(const std::string& name) const {
  for (const auto& c : checks) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::vector<StudyInfo> ListStudies() {
  std::vector<StudyInfo> v;
  for (const auto& e : Registry()) v.push_back(e.info);
  return v;
}

StudyOutcome Reproduce(const std::string& name, const fs::path& out_dir, const StudyOptions& options) {
  const Entry* entry = nullptr;
  std::string known;
  for (const auto& e : Registry()) {
    if (e.info.name == name) entry = &e;
    known += (known.empty() ? "" : ", ") + e.info.name;
  }
  if (!entry) throw Error("unknown study '" + name + "'; studies: " + known + " (`uvtrack reproduce --list`)");

  output::StagedDirectory stage(out_dir, "report.json");
  internal::StudyContext ctx;
  ctx.dir = stage.dir();
  ctx.options = &options;
  ctx.study = name;
  internal::StudyProgress progress;
  progress.planned_runs = entry->info.planned_runs;
  progress.planned_simulated_s = entry->info.planned_simulated_s;
  ctx.progress = &progress;
  const auto t0 = std::chrono::steady_clock::now();
  internal::StudyContent content;
  try {
    content = entry->run(ctx);
  } catch (const WriteError&) {
    throw;  // a full disk is not a failure of the study: the CLI reports it and removes the folder
  } catch (const Error& e) {
    // The shipped cases are validated inputs: an error while running or analysing them (e.g. a run
    // that ended before a window the analysis needs) is a failure of the study, not bad user input.
    throw std::runtime_error("study " + name + " could not be completed: " + e.what());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  StudyOutcome out;
  out.study = name;
  out.checks = content.checks;
  out.runs = content.runs;
  out.diverged_runs = content.diverged_runs;
  out.wall_seconds = wall;
  out.simulations = progress.runs;
  out.simulated_seconds = progress.simulated_s;  // every started run has finished here

  output::Json j = output::Json::Object();
  j.Set("study", name);
  j.Set("paper", content.paper);
  j.Set("command", "uvtrack reproduce " + name + " --out DIR");
  output::Json checks = output::Json::Array();
  for (const auto& c : content.checks) checks.Push(CheckJson(c));
  j.Set("checks", checks);
  output::Json summary = output::Json::Object();
  summary.Set("checks", static_cast<unsigned long long>(out.checks.size()));
  summary.Set("passed", static_cast<unsigned long long>(out.passed()));
  summary.Set("runs", static_cast<unsigned long long>(out.runs));
  summary.Set("diverged_runs", static_cast<unsigned long long>(out.diverged_runs));
  j.Set("summary", summary);
  j.Set("details", content.details);
  output::WriteTextFile(ctx.dir / "report.json", j.Dump(2) + "\n");

  std::ostringstream md;
  md << "# Reproduction study `" << name << "`\n\n"
     << "**Paper:** " << content.paper << "\n\n"
     << "Regenerate with `uvtrack reproduce " << name << " --out DIR` (deterministic: the same build gives the "
     << "same logs and numbers). Scenario files: `scenarios/studies/" << name << "/`; every run's resolved scenario "
     << "and log are under `runs/`.\n\n"
     << content.summary_md << "\n\n"
     << "## Checks (" << out.passed() << " of " << out.checks.size() << " pass)\n\n"
     << "A criterion is fixed in the study's code before it is evaluated (docs/studies/" << name
     << ".md explains each); a failing check is reported, not tuned away.\n\n"
     << ChecksTable(content.checks) << "\n"
     << content.body_md;
  output::WriteTextFile(ctx.dir / "report.md", md.str());
  // report.html (docs/reports.md): the same text, the figures inlined; staged like the rest.
  output::HtmlReportOptions html;
  html.title = "uvtrack reproduce " + name;
  html.render.base_dir = ctx.dir;
  html.figure_dirs = {"figures"};
  html.plots = options.plots;
  html.list_subfolders = {"runs"};
  html.source_name = "report.md";
  output::WriteHtmlReport(ctx.dir / "report.html", md.str(), html);
  stage.Commit();
  return out;
}

}  // namespace uvtrack::study
