// uvtrack command-line tool: parses arguments, calls the library, catches errors.
// Exit codes: 0 success, 2 bad input (nothing written), 3 a run diverged (its outputs are
// written), 4 `reproduce --fail-on-check` and a check failed (the report is written),
// 1 unexpected internal error. `campaign` exits 0 when every run is stored, diverged ones included
// (they are results, docs/campaigns.md), and 130/143 when interrupted (the database resumes).
#include <CLI/CLI.hpp>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "campaign_command.hpp"
#include "cli_common.hpp"
#include "mpi_campaign.hpp"
#include "tune_command.hpp"
#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/estimation/cross_validation.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/output/json.hpp"
#include "uvtrack/output/progress.hpp"
#include "uvtrack/output/staging.hpp"
#include "uvtrack/output/table.hpp"
#include "uvtrack/model/dynamics.hpp"
#include "uvtrack/model/vehicle_model.hpp"
#include "uvtrack/scenario/runner.hpp"
#include "uvtrack/scenario/scenario.hpp"
#include "uvtrack/study/study.hpp"

namespace {

using namespace uvtrack;

constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitCheckFailed = 4;

std::string FormatMatrix(const Matrix6& M, int indent) {
  std::ostringstream os;
  for (int i = 0; i < 6; ++i) {
    os << std::string(indent, ' ');
    for (int j = 0; j < 6; ++j) os << std::setw(11) << FormatNumber(M(i, j), 5);
    os << "\n";
  }
  return os.str();
}

std::string FormatVector(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os << "[";
  for (int i = 0; i < v.size(); ++i) os << (i ? ", " : "") << FormatNumber(v[i], 6);
  os << "]";
  return os.str();
}

std::string DofList(DofMask m) {
  std::string s;
  for (int i = 0; i < 6; ++i) {
    if (m.has(i)) s += (s.empty() ? "" : ", ") + std::string(kDofNames[i]);
  }
  return s.empty() ? "none" : s;
}

int ShowVehicle(const std::string& name) {
  const scenario::VehicleInfo v = scenario::LoadVehicle(name);
  const model::VehicleModel m(v.params);
  const auto& p = v.params;
  std::cout << "vehicle: " << v.name << "\n"
            << "file: " << v.file << "\n"
            << "description: " << v.description << "\n\n"
            << "mass m = " << p.mass << " kg, W = " << p.weight << " N, B = " << p.buoyancy << " N\n"
            << "r_g = " << FormatVector(p.r_g) << " m, r_b = " << FormatVector(p.r_b) << " m\n"
            << "locked DOFs: " << DofList(p.locked) << "\n\n"
            << "M_RB (rigid body, about CO):\n" << FormatMatrix(m.M_RB(), 2) << "\n"
            << "M_A (added mass):\n" << FormatMatrix(p.M_A, 2) << "\n"
            << "M = M_RB + M_A:\n" << FormatMatrix(m.M(), 2) << "\n"
            << "added-mass Coriolis: "
            << (p.added_mass_coriolis == model::AddedMassCoriolis::kFull
                    ? "full"
                    : p.added_mass_coriolis == model::AddedMassCoriolis::kNoMunk ? "no_munk" : "none")
            << "\n\n"
            << "D_lin (linear damping):\n" << FormatMatrix(p.D_lin, 2) << "\n"
            << "D_quad (diagonal quadratic): " << FormatVector(p.D_quad) << "\n";
  if (p.has_coupled_quadratic) {
    for (int i = 0; i < 6; ++i) std::cout << "D_" << i + 1 << " (coupled quadratic):\n" << FormatMatrix(p.D_coupled[i], 2);
  }
  if (!p.hydro_terms.empty()) {
    std::cout << "\nhydrodynamic-derivative terms (right-hand side, SNAME sign):\n";
    for (const auto& t : p.hydro_terms) {
      std::cout << "  " << std::left << std::setw(12) << t.name << std::right << " on " << std::setw(5)
                << kTauNames[t.dof] << ": " << std::setw(10) << t.coeff << " *";
      for (int k = 0; k < t.n_factors; ++k) {
        const std::string f(kNuNames[t.index[k]]);
        std::cout << " " << (t.absolute[k] ? "|" + f + "|" : f);
      }
      std::cout << "\n";
    }
  }
  const Vector6 g0 = model::RestoringForce(p, Matrix3::Identity());
  std::cout << "\ng(eta) at zero attitude: " << FormatVector(g0) << "\n";
  if (v.default_actuation) {
    const auto& a = *v.default_actuation;
    std::cout << "\ndefault actuation: " << a.type() << ", actuated DOFs: " << DofList(a.actuated()) << "\n"
              << "  tau_min: " << FormatVector(a.tau_min()) << "\n  tau_max: " << FormatVector(a.tau_max()) << "\n"
              << "  channels:";
    for (const auto& c : a.channel_names()) std::cout << " " << c;
    std::cout << "\n";
  } else {
    std::cout << "\ndefault actuation: none (generalized force on all DOFs unless a scenario says otherwise)\n";
  }
  std::cout << "\nsources:\n";
  for (const auto& [k, s] : v.sources) std::cout << "  [" << k << "] " << s << "\n";
  std::cout << "\nprovenance:\n";
  std::size_t w = 0;
  for (const auto& r : v.provenance) w = std::max(w, r.key.size());
  for (const auto& r : v.provenance) std::cout << "  " << std::left << std::setw(static_cast<int>(w)) << r.key << "  " << r.source << "\n";
  if (!v.missing_provenance.empty()) {
    std::cout << "\nWARNING: numbers without provenance:";
    for (const auto& k : v.missing_provenance) std::cout << " " << k;
    std::cout << "\n";
  }
  return 0;
}

void PrintEffects(const scenario::Scenario& s) {
  std::cerr << "scenario: " << s.name() << "\n";
  for (const auto& e : s.EffectSummary()) std::cerr << "  " << e << "\n";
}

/// Wall time and peak memory of the runs (stderr: they differ between machines and runs).
void PrintResources(const std::vector<scenario::RunSummary>& runs) {
  double wall = 0.0;
  for (const auto& r : runs) wall += r.wall_seconds;
  // The process's peak so far: the runs and everything written after them (plots included).
  std::cerr << "simulated in " << std::fixed << std::setprecision(1) << wall << " s, peak memory "
            << std::setprecision(1) << scenario::PeakRssMib() << " MiB\n";
  std::cerr.unsetf(std::ios::floatfield);
}

int Report(const std::vector<scenario::RunSummary>& runs) {
  int code = 0;
  for (const auto& r : runs) {
    if (r.status != sim::RunStatus::kReachedEnd) {
      std::cerr << "run '" << r.controller << "' " << sim::ToString(r.status) << ": " << r.reason << "\n";
      code = kExitDiverged;
    }
  }
  return code;
}

/// `uvtrack identify`: cross-validation of the parameter sets an adaptive run logged (seed 000 §III-D).
int Identify(const std::string& estimates_csv, const std::string& recorded_csv, const std::vector<double>& times,
             const std::string& model_name, bool linear_hold, const std::string& out_dir) {
  if (times.empty()) {
    std::cerr << "error: --times needs at least one time, e.g. --times 250,1000,5000\n";
    return kExitBadInput;
  }
  // The output folder is checked before any work (a folder uvtrack will not replace is reported
  // before results are printed) and created only once the results exist (bad logs write nothing).
  if (!out_dir.empty()) output::StagedDirectory::CheckDestination(out_dir, "identify.json");
  const sim::Log adaptive = output::ReadLogCsv(estimates_csv);
  const sim::Log recorded = output::ReadLogCsv(recorded_csv);
  estimation::CrossValidationOptions opt;
  if (model_name == "auto") {
    opt.model = estimation::DetectParamModel(adaptive);
  } else {
    opt.model = model_name == "241" ? model::Se3ParamModel::kCoupled241 : model::Se3ParamModel::kUncoupled16;
  }
  if (linear_hold) opt.replay.control_hold = estimation::ForceHold::kLinear;
  opt.keep_replays = !out_dir.empty();
  const estimation::CrossValidationResult r = estimation::CrossValidate(adaptive, times, recorded, opt);

  // Fixed columns (a longer cell pushes the rest of its line right); a diverged replay's reason below its row.
  std::vector<std::string> header = {"t_est_s", "replay"};
  std::vector<std::size_t> widths = {10, 12};
  for (auto st : metrics::StateMae::kStates) {
    header.push_back("mae_" + std::string(st));
    widths.push_back(11);
  }
  output::TextTable table(header);
  output::Json entries = output::Json::Array();
  for (const auto& e : r.entries) {
    std::vector<std::string> row = {FormatNumber(e.t_estimate, 6), e.diverged() ? "diverged" : "complete"};
    output::Json j = output::Json::Object();
    j.Set("t_requested", e.t_requested);
    j.Set("t_estimate", e.t_estimate);
    j.Set("status", std::string(sim::ToString(e.status)));
    if (!e.reason.empty()) j.Set("reason", e.reason);
    j.Set("t_end", e.t_end);
    j.Set("physics", e.physics == estimation::ReplayPhysics::kCoreVehicleModel ? "core_vehicle_model" : "equation_1");
    output::Json mae = output::Json::Object(), mae_rep = output::Json::Object();
    for (std::size_t k = 0; k < metrics::StateMae::kStates.size(); ++k) {
      const double v = e.mae.mae[k];
      row.push_back(FormatNumberOr(v, 4, "n/a"));
      mae.Set(std::string(metrics::StateMae::kStates[k]), v);
      mae_rep.Set(std::string(metrics::StateMae::kStates[k]), e.mae_replayed.mae[k]);
    }
    table.AddRow(row);
    if (e.diverged()) table.AddNote("    diverged at t = " + FormatNumber(e.t_end, 6) + " s: " + e.reason);
    j.Set("mae", mae);
    j.Set("mae_until_divergence", mae_rep);
    output::Json theta = output::Json::Object();
    const auto& names = model::ThetaNames(opt.model);
    for (int k = 0; k < e.theta.size(); ++k) theta.Set(names[static_cast<std::size_t>(k)], e.theta[k]);
    j.Set("theta", theta);
    entries.Push(j);
  }
  const std::string text = table.Text({.gap = "", .widths = widths});
  std::cout << text;
  if (!out_dir.empty()) {
    auto stage = std::make_unique<output::StagedDirectory>(out_dir, "identify.json");
    output::Json doc = output::Json::Object();
    doc.Set("estimates", estimates_csv);
    doc.Set("recorded", recorded_csv);
    doc.Set("model", opt.model == model::Se3ParamModel::kCoupled241 ? "coupled241" : "uncoupled16");
    doc.Set("entries", entries);
    output::WriteTextFile(stage->dir() / "identify.json", doc.Dump(2) + "\n");
    output::WriteTextFile(stage->dir() / "identify.txt", text);
    for (std::size_t i = 0; i < r.entries.size(); ++i) {
      if (r.entries[i].replay.rows() > 0) {
        // Index first: two requested times may select the same logged row.
        std::ostringstream name;
        name << "replay_" << i << "_t" << std::fixed << std::setprecision(3) << r.entries[i].t_estimate << ".csv";
        output::WriteLogCsv(r.entries[i].replay, stage->dir() / name.str());
      }
    }
    stage->Commit();
    std::cout << "results written to " << out_dir << "\n";
  }
  return 0;
}

int Reproduce(const std::string& name, const std::string& out_dir, bool list, bool no_plots, bool quiet,
              bool fail_on_check) {
  if (list) {
    for (const auto& s : study::ListStudies()) {
      std::cout << std::left << std::setw(24) << s.name << s.description << "\n" << std::string(24, ' ') << s.paper
                << "\n" << std::string(24, ' ') << s.planned_runs << " simulations, "
                << output::DurationText(s.planned_simulated_s) << " simulated\n";
    }
    return 0;
  }
  if (name.empty() || out_dir.empty()) {
    std::cerr << "error: reproduce needs a study name and --out DIR (e.g. uvtrack reproduce underactuated-ntsmc "
                 "--out out/ntsmc); `uvtrack reproduce --list` lists the studies\n";
    return kExitBadInput;
  }
  study::StudyOptions opt;
  opt.plots = !no_plots;
  opt.progress = quiet ? nullptr : &std::cerr;
  opt.warnings = &std::cerr;
  const study::StudyOutcome r = study::Reproduce(name, out_dir, opt);
  std::cout << "study " << r.study << ": " << r.passed() << " of " << r.checks.size() << " checks pass (" << r.runs
            << " runs, " << r.diverged_runs << " diverged, " << std::fixed << std::setprecision(1) << r.wall_seconds
            << " s)\n";
  std::cout.unsetf(std::ios::fixed);
  for (const auto& c : r.checks) {
    std::cout << "  " << (c.pass ? "pass " : "FAIL ") << std::left << std::setw(34) << c.name << " ours "
              << FormatNumber(c.ours, 4) << " " << c.unit << "\n";
  }
  std::cout << "report written to " << out_dir << "/report.md and report.html\n";
  return fail_on_check && r.passed() != r.checks.size() ? kExitCheckFailed : 0;
}

}  // namespace

/// Ctrl-C / SIGTERM: ask the library to stop (the running simulation stops at its next step and no
/// result folder is committed; the staging folder is removed). One-shot (SA_RESETHAND): a second
/// signal terminates at once.
void OnSignal(int sig) { uvtrack::RequestCancel(sig); }

void InstallSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int InterruptedExit() {
  const int sig = uvtrack::CancelSignal();
  std::cerr << "interrupted by signal " << sig << " (" << (sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "?")
            << "): stopped; nothing was written (the staging folder was removed)\n";
  return 128 + sig;
}

int main(int argc, char** argv) {
  InstallSignalHandlers();
  CLI::App app{"uvtrack: trajectory-tracking control of underwater vehicles"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "uvtrack 0.1.0");

  std::string scenario_file, out_dir, controller_name, list_what, show_what, show_name, study_name;
  std::string estimates_csv, recorded_csv, id_model = "auto";
  std::vector<double> id_times;
  bool linear_hold = false;
  std::vector<std::string> sets;
  bool no_plots = false, quiet = false, list_studies = false, fail_on_check = false;

  auto add_common = [&](CLI::App* c, bool with_out) {
    c->add_option("scenario", scenario_file, "scenario YAML file")->required()->check(CLI::ExistingFile);
    if (with_out) c->add_option("--out", out_dir, "output folder (replaced when the run completes)")->required();
    c->add_option("--set", sets, "override before validation: dotted.key=value (repeatable), e.g. simulation.dt=0.005");
    if (with_out) c->add_flag("--no-plots", no_plots, "do not write plots");
    c->add_flag("-q,--quiet", quiet, "no progress or effect summary on stderr");
  };
  CLI::App* run = app.add_subcommand("run", "simulate one controller of a scenario and write its results");
  add_common(run, true);
  run->add_option("--controller", controller_name, "controller name (default: the first)");
  CLI::App* compare = app.add_subcommand("compare", "run every controller of a scenario on identical conditions");
  add_common(compare, true);
  CLI::App* validate = app.add_subcommand("validate", "check a scenario and print it fully resolved");
  add_common(validate, false);
  std::vector<std::string> list_kinds = {"vehicles"};
  std::string list_help = "vehicles";
  for (std::string_view k : scenario::ComponentKinds()) {
    list_kinds.emplace_back(k);
    list_help.append(" | ").append(k);
  }
  CLI::App* list = app.add_subcommand("list", "list shipped vehicles or the registered types of a component kind");
  list->add_option("what", list_what, list_help)->required()->check(CLI::IsMember(list_kinds));
  CLI::App* show = app.add_subcommand("show", "show a vehicle: resolved matrices and provenance");
  show->add_option("what", show_what, "vehicle")->required()->check(CLI::IsMember({"vehicle"}));
  show->add_option("name", show_name, "vehicle name or path to a vehicle file")->required();
  CLI::App* reproduce = app.add_subcommand("reproduce", "run a paper's reproduction study and write report.json, report.md, report.html and figures");
  reproduce->add_option("study", study_name, "study name (see --list)");
  reproduce->add_option("--out", out_dir, "output folder (replaced when the study completes)");
  reproduce->add_flag("--list", list_studies, "list the studies");
  reproduce->add_flag("--no-plots", no_plots, "do not write figures");
  reproduce->add_flag("--fail-on-check", fail_on_check, "exit with code 4 when a check fails");
  reproduce->add_flag("-q,--quiet", quiet, "no progress on stderr");
  uvtrack::cli::TuneCommand tc;
  std::string tune_method = "slsqp";
  CLI::App* tune = app.add_subcommand("tune", "choose numeric scenario fields (gains) that minimise a metric objective (NLopt)");
  tune->add_option("scenario", tc.scenario_file, "scenario YAML file")->required()->check(CLI::ExistingFile);
  tune->add_option("--out", tc.out_dir, "output folder (replaced when tuning completes)")->required();
  tune->add_option("--params", tc.params_text,
                   "fields and bounds: path=lower:upper,... (a path may select a vector, e.g. controllers[0].kp=0:200)")
      ->required();
  tune->add_option("--controller", tc.controller_name, "controller whose runs are scored (default: the first)");
  tune->add_option("--method", tune_method, "slsqp (finite-difference gradients), cobyla or bobyqa")
      ->check(CLI::IsMember({"slsqp", "cobyla", "bobyqa"}));
  tune->add_option("--objective", tc.objective_text, "weighted metrics, e.g. pos_rmse=1,effort=1e-6 (default pos_rmse=1)");
  tune->add_option("--seeds", tc.options.seeds, "realisations averaged per evaluation (run seeds seed .. seed+N-1)")
      ->check(CLI::Range(1, 10000));
  tune->add_option("--max-iterations", tc.options.minimize.max_iterations, "optimiser iterations (default 50)")
      ->check(CLI::Range(1, 100000));
  tune->add_option("--threads", tc.options.threads, "worker threads (default: all cores)");
  tune->add_option("--fd-step", tc.options.minimize.fd_step,
                   "finite-difference step as a fraction of each bound range (default 1e-4)");
  tune->add_option("--set", tc.sets, "override before validation: dotted.key=value (repeatable)");
  tune->add_flag("--no-plots", no_plots, "do not write the history figure");
  tune->add_flag("-q,--quiet", quiet, "no progress on stderr");
  CLI::App* identify = app.add_subcommand(
      "identify", "cross-validate identified models: replay the estimates an adaptive run logged against a recorded run");
  identify->add_option("--estimates", estimates_csv, "log.csv of the adaptive run (columns tel.theta.*)")
      ->required()
      ->check(CLI::ExistingFile);
  identify->add_option("--recorded", recorded_csv, "log.csv of the run to predict (its force and initial state drive the replay)")
      ->required()
      ->check(CLI::ExistingFile);
  identify->add_option("--times", id_times, "times of the estimates to use, s (e.g. 250,1000,5000)")->required()->delimiter(',');
  identify->add_option("--model", id_model, "parameter model of the estimates")->check(CLI::IsMember({"auto", "16", "241"}));
  identify->add_flag("--linear-hold", linear_hold, "interpolate the recorded force linearly (for logs slower than the controller)");
  identify->add_option("--out", out_dir, "write identify.json, identify.txt and the replays here (replaced when complete)");
  uvtrack::cli::CampaignCommand cc;
  CLI::App* campaign = app.add_subcommand(
      "campaign", "run a campaign (controllers x scenarios x grid/sampled parameters x seeds) in parallel into SQLite");
  campaign->add_option("campaign", cc.campaign_file, "campaign YAML file (docs/campaigns.md)")->required()->check(CLI::ExistingFile);
  campaign->add_option("--out", cc.out_dir, "output folder: campaign.sqlite, summary.md, summary.json (resumed when it exists)")
      ->required();
  campaign->add_option("--threads", cc.threads,
                       "worker threads (default: all cores; under mpirun, rank 0's threads, default 1)");
  campaign->add_flag("--keep-logs", cc.keep_logs, "write every run's log to DIR/logs/run_<index>.csv");
  campaign->add_option("--keep-worst", cc.keep_worst, "write the logs of the N worst runs to DIR/worst/ (re-simulated)");
  campaign->add_option("--worst-metric", cc.worst_metric, "metric ranking the worst runs (default pos_rmse; failed runs first)");
  bool campaign_no_plots = false;
  campaign->add_flag("--no-plots", campaign_no_plots, "do not draw the robustness matrix (gnuplot)");
  campaign->add_flag("-q,--quiet", quiet, "no progress on stderr");
  std::string report_dir;
  CLI::App* campaign_report =
      app.add_subcommand("campaign-report", "re-render a campaign's summary.md, summary.json and report.html from its database");
  campaign_report->add_option("dir", report_dir, "the campaign's --out folder")->required();
  campaign_report->add_flag("--no-plots", campaign_no_plots, "do not draw the robustness matrix (gnuplot)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  try {
    if (*list) {
      if (list_what == "vehicles") {
        for (const auto& v : scenario::ListVehicles()) {
          const auto info = scenario::LoadVehicle(v);
          std::cout << std::left << std::setw(20) << v << info.description << "\n";
        }
      } else {
        const auto types = scenario::ListComponentTypes(list_what);
        std::size_t width = 20;
        for (const auto& kv : types) width = std::max(width, kv.first.size() + 2);
        for (const auto& [k, d] : types) std::cout << std::left << std::setw(static_cast<int>(width)) << k << d << "\n";
      }
      return 0;
    }
    if (*show) return ShowVehicle(show_name);
    if (*identify) {
      return Identify(estimates_csv, recorded_csv, id_times, id_model, linear_hold, out_dir);
    }
    if (*reproduce) return Reproduce(study_name, out_dir, list_studies, no_plots, quiet, fail_on_check);
    if (*campaign) {
      cc.plots = !campaign_no_plots;
      // Started by mpirun (or another MPI launcher): one process of a distributed campaign.
      if (uvtrack::cli::MpiLaunch().size > 0) return uvtrack::cli::RunCampaignCommandMpi(cc, quiet);
      return uvtrack::cli::RunCampaignCommand(cc, quiet);
    }
    if (*campaign_report) return uvtrack::cli::RunCampaignReportCommand(report_dir, !campaign_no_plots);
    if (*tune) {
      tc.options.minimize.method = uvtrack::tune::ParseMethod(tune_method);
      return uvtrack::cli::RunTuneCommand(tc, quiet, !no_plots);
    }

    const scenario::Scenario s = scenario::Scenario::Load(scenario_file, sets);
    for (const auto& w : s.warnings()) std::cerr << "warning: " << w << "\n";
    if (*validate) {
      std::cout << s.ResolvedYaml();
      if (!quiet) PrintEffects(s);
      return 0;
    }
    scenario::RunOutputOptions opt;
    opt.plots = !no_plots;
    opt.progress = quiet ? nullptr : &std::cerr;
    opt.warnings = &std::cerr;
    if (!quiet) PrintEffects(s);
    if (*run) {
      const std::size_t idx = uvtrack::cli::ControllerIndex(s, controller_name, scenario_file);
      const auto sum = scenario::RunAndWrite(s, idx, out_dir, opt);
      std::cout << scenario::MetricsTable({sum}, false);
      std::cout << "results written to " << out_dir << "\n";
      if (!quiet) PrintResources({sum});
      return Report({sum});
    }
    const auto sums = scenario::CompareAndWrite(s, out_dir, opt);
    std::cout << scenario::MetricsTable(sums, false);
    std::cout << "results written to " << out_dir << "\n";
    if (!quiet) PrintResources(sums);
    return Report(sums);
  } catch (const uvtrack::Interrupted&) {
    return InterruptedExit();
  } catch (const uvtrack::Error& e) {
    if (uvtrack::CancelRequested()) return InterruptedExit();  // e.g. gnuplot killed by the same Ctrl-C
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    if (uvtrack::CancelRequested()) return InterruptedExit();
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
}
