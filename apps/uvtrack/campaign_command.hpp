// `uvtrack campaign CAMPAIGN --out DIR` and `uvtrack campaign-report DIR` (docs/campaigns.md).
#pragma once

#include <cstddef>
#include <string>

#include "uvtrack/campaign/campaign.hpp"

namespace uvtrack::cli {

struct CampaignCommand {
  std::string campaign_file;
  std::string out_dir;
  unsigned threads = 0;       ///< 0: all cores
  bool keep_logs = false;     ///< DIR/logs/run_<index>.csv for every run
  std::size_t keep_worst = 0; ///< DIR/worst/run_<index>.csv for the N worst runs
  std::string worst_metric = "pos_rmse";
  bool plots = true;          ///< DIR/plots/robustness_<first report metric>.png (gnuplot)
};

/// Loads and checks the campaign (uvtrack::Error, exit 2, before anything is written), runs the
/// runs not yet in DIR/campaign.sqlite, then writes DIR/summary.{md,json} (and the robustness
/// plot when gnuplot is there) and prints the summary.
/// Returns 0 when every run is stored (diverged runs are results), 128 + signal when interrupted
/// (the database keeps the runs stored so far; the same command resumes).
int RunCampaignCommand(const CampaignCommand& c, bool quiet);

/// The base scenarios' warnings, on stderr.
void PrintCampaignWarnings(const campaign::Campaign& c);

/// The part of RunCampaignCommand after the campaign is loaded, planned and its folder checked:
/// executes it (with `remote` workers besides this process's threads when not null; --threads
/// unset means `default_threads`, 0 = all cores), then writes and prints the summaries.
int ExecuteCampaign(const campaign::Campaign& c, const campaign::Plan& plan, const CampaignCommand& cmd, bool quiet,
                    campaign::RemoteWorkers* remote, unsigned default_threads = 0);

/// Re-renders DIR/summary.{md,json} (and the robustness plot) from DIR/campaign.sqlite alone and
/// prints the summary.
int RunCampaignReportCommand(const std::string& out_dir, bool plots);

}  // namespace uvtrack::cli
