// `uvtrack campaign` and `uvtrack campaign-report` (docs/campaigns.md): the command-line face of
// campaign::LoadCampaign, MakePlan, Execute and the summaries.
#include "campaign_command.hpp"

#include <signal.h>

#include <iostream>
#include <sstream>
#include <utility>
#include <vector>

#include "uvtrack/campaign/campaign.hpp"
#include "uvtrack/common/cancel.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/output/plots.hpp"
#include "uvtrack/output/progress.hpp"

namespace uvtrack::cli {

namespace {

/// Progress on stderr (output::ProgressLine): runs done/total, the rate of this session, the ETA
/// and the failures so far; always a last line.
class ProgressPrinter {
 public:
  void operator()(const campaign::Progress& p) {
    const bool last = p.done == p.total;
    const std::size_t now_done = p.done - p.done_before;
    const double rate = p.elapsed_s > 0.0 ? static_cast<double>(now_done) / p.elapsed_s : 0.0;
    std::ostringstream os;
    os << "  " << p.done << "/" << p.total << " runs";
    if (p.done_before > 0) os << " (" << p.done_before << " resumed)";
    os << ", " << FormatNumber(rate, 3) << " runs/s";
    if (!last) os << ", " << output::EtaText(static_cast<double>(p.total - p.done), rate);
    os << ", " << p.failures << " failed";
    line_.Show(os.str(), last);
  }
  /// Ends a pending \r line (before other messages).
  void Finish() { line_.Break(); }

 private:
  output::ProgressLine line_ = output::ProgressLine::ForStderr(&std::cerr);
};

/// The robustness matrix and the distribution plot of the first report metric; a missing gnuplot
/// or a failed figure is a warning (the database and the summaries are the results).
void MaybePlot(const std::string& out_dir, const campaign::Summary& s, bool plots) {
  if (!plots || s.report_metrics.empty()) return;
  if (!output::GnuplotAvailable()) {
    std::cerr << "warning: gnuplot (with pngcairo) not found: no robustness or distribution plot\n";
    return;
  }
  using Writer = std::vector<std::filesystem::path> (*)(const std::filesystem::path&, const campaign::Summary&,
                                                        const std::string&);
  const std::pair<const char*, Writer> figures[] = {{"robustness", &campaign::WriteRobustnessPlot},
                                                    {"distribution", &campaign::WriteDistributionPlot}};
  for (const auto& [name, write] : figures) {
    try {
      write(out_dir, s, s.report_metrics.front());
    } catch (const WriteError&) {
      throw;  // a full disk is never a warning (docs/outputs.md, "Output integrity")
    } catch (const Error& e) {
      std::cerr << "warning: no " << name << " plot: " << e.what() << "\n";
    }
  }
}

int Interrupted(const campaign::Outcome* o, const std::string& out_dir) {
  const int sig = CancelSignal();
  std::cerr << "interrupted by signal " << sig << " (" << (sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "?")
            << "): stopped";
  if (o) std::cerr << " with " << o->done_before + o->done_now << " of " << o->total << " runs";
  std::cerr << " in " << campaign::DatabasePath(out_dir).string()
            << " (consistent; the runs in flight were dropped); run the same command again to resume\n";
  return 128 + sig;
}

}  // namespace

void PrintCampaignWarnings(const campaign::Campaign& c) {
  for (const auto& b : c.scenarios) {
    for (const auto& w : b.scenario->warnings()) std::cerr << "warning: " << w << "\n";
  }
}

int RunCampaignCommand(const CampaignCommand& cmd, bool quiet) {
  const campaign::Campaign c = campaign::LoadCampaign(cmd.campaign_file);
  PrintCampaignWarnings(c);
  const campaign::Plan plan = campaign::MakePlan(c);
  campaign::CheckOutputFolder(c, cmd.out_dir);
  return ExecuteCampaign(c, plan, cmd, quiet, nullptr);
}

int ExecuteCampaign(const campaign::Campaign& c, const campaign::Plan& plan, const CampaignCommand& cmd, bool quiet,
                    campaign::RemoteWorkers* remote, unsigned default_threads) {
  if (CancelRequested()) return Interrupted(nullptr, cmd.out_dir);

  campaign::ExecuteOptions opt;
  opt.threads = cmd.threads > 0 ? cmd.threads : default_threads;
  opt.keep_logs = cmd.keep_logs;
  opt.remote = remote;
  ProgressPrinter printer;
  if (!quiet) {
    std::cerr << "campaign " << c.name << ": " << plan.runs.size() << " runs (" << c.scenarios.size() << " scenario(s), "
              << plan.points.size() << " point(s), " << c.seeds << " seed(s) per point)\n";
    opt.progress = [&printer](const campaign::Progress& p) { printer(p); };
  }
  const campaign::Outcome o = campaign::Execute(c, plan, cmd.out_dir, opt);
  printer.Finish();
  if (o.interrupted) return Interrupted(&o, cmd.out_dir);
  if (remote != nullptr && !quiet) {
    std::cerr << "  " << o.done_now - o.done_remote << " run(s) simulated by this process's " << o.threads
              << " thread(s), " << o.done_remote << " by the other processes\n";
  }
  if (cmd.keep_worst > 0) {
    try {
      campaign::KeepWorst(c, plan, cmd.out_dir, cmd.keep_worst, cmd.worst_metric);
    } catch (const uvtrack::Interrupted&) {
      return Interrupted(&o, cmd.out_dir);
    } catch (const WriteError&) {
      throw;
    } catch (const Error& e) {
      // The runs are stored; the summaries are still written.
      std::cerr << "warning: --keep-worst: " << e.what() << "\n";
    }
  }
  const campaign::Summary s = campaign::ReadSummary(cmd.out_dir);
  campaign::WriteSummaryFiles(cmd.out_dir, s);
  MaybePlot(cmd.out_dir, s, cmd.plots);
  campaign::WriteHtmlReport(cmd.out_dir, s, cmd.plots);
  std::cout << campaign::SummaryMarkdown(s);
  std::cout << "campaign " << c.name << ": " << s.done << " runs (" << o.done_now << " this session, " << o.done_before
            << " already stored), " << s.failures << " did not reach their end; results in " << cmd.out_dir
            << " (campaign.sqlite, summary.md, summary.json, report.html)\n";
  return 0;
}

int RunCampaignReportCommand(const std::string& out_dir, bool plots) {
  const campaign::Summary s = campaign::ReadSummary(out_dir);
  campaign::WriteSummaryFiles(out_dir, s);
  MaybePlot(out_dir, s, plots);
  campaign::WriteHtmlReport(out_dir, s, plots);
  std::cout << campaign::SummaryMarkdown(s);
  std::cout << "summary written to " << out_dir << "/summary.md, summary.json and report.html\n";
  return 0;
}

}  // namespace uvtrack::cli
