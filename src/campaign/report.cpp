// A campaign's aggregates, read from its database alone (campaign.hpp, docs/campaigns.md
// "Summaries").
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "campaign/database.hpp"
#include "uvtrack/campaign/campaign.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/output/html_report.hpp"
#include "uvtrack/output/json.hpp"
#include "uvtrack/output/staging.hpp"
#include "uvtrack/output/table.hpp"

namespace uvtrack::campaign {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

MetricStats Stats(const std::string& name, const std::string& unit, const std::vector<double>& v) {
  MetricStats s;
  s.name = name;
  s.unit = unit;
  s.n = v.size();
  s.values = v;
  s.mean = s.std = s.median = s.p5 = s.p95 = kNaN;
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() >= 2) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(v.size() - 1));  // sample standard deviation
  }
  s.median = metrics::Percentile(v, 50.0);
  s.p5 = metrics::Percentile(v, 5.0);
  s.p95 = metrics::Percentile(v, 95.0);
  return s;
}

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : s) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

void WriteWhole(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  output::WriteTextFile(tmp, text);
  output::MoveIntoPlace(tmp, path);
}

}  // namespace

Summary ReadSummary(const fs::path& out_dir) {
  const fs::path file = DatabasePath(out_dir);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw Error("no campaign database " + file.string() + " (run uvtrack campaign first)");
  db::Database d(file, db::Database::Mode::kReadOnly);
  if (!db::HasCampaignTable(&d)) throw Error(file.string() + " is not a campaign database");
  Summary s;
  {
    db::Statement st(d.handle(),
                     "SELECT name, campaign_file, uvtrack_version, started_at, ended_at, total_runs, report_metrics "
                     "FROM campaign WHERE id = 1");
    if (!st.Step()) throw Error(file.string() + " holds no campaign");
    s.name = st.Text(0);
    s.campaign_file = st.Text(1);
    s.version = st.Text(2);
    s.started_at = st.Text(3);
    s.ended_at = st.Text(4);
    s.total = static_cast<std::size_t>(st.Int(5));
    s.report_metrics = SplitComma(st.Text(6));
  }
  std::vector<bool> is_grid;
  {
    db::Statement st(d.handle(), "SELECT path, kind FROM parameters WHERE campaign_id = 1 ORDER BY position");
    while (st.Step()) {
      s.parameters.push_back(st.Text(0));
      is_grid.push_back(st.Text(1) == "grid");
    }
  }
  std::vector<std::pair<std::string, std::string>> scenarios;  // file, vehicle
  {
    db::Statement st(d.handle(), "SELECT file, vehicle FROM scenarios WHERE campaign_id = 1 ORDER BY scenario_index");
    while (st.Step()) scenarios.emplace_back(st.Text(0), st.Text(1));
  }
  // Metric names in the order they were first stored, with units.
  std::vector<std::pair<std::string, std::string>> metric_names;
  std::map<std::string, std::size_t> metric_pos;
  {
    db::Statement st(d.handle(), "SELECT name, unit FROM metric_info ORDER BY rowid");
    while (st.Step()) {
      metric_pos[st.Text(0)] = metric_names.size();
      metric_names.emplace_back(st.Text(0), st.Text(1));
    }
  }

  // Runs, grouped by (scenario, controller, grid point) in run-index order.
  std::map<std::tuple<std::int64_t, std::string, std::int64_t>, std::size_t> group_of;
  std::map<std::int64_t, std::size_t> run_group;  // complete runs only
  std::map<std::size_t, std::int64_t> first_run;  // group -> its first run index
  {
    db::Statement st(d.handle(),
                     "SELECT run_index, scenario_index, controller, grid_index, status FROM runs WHERE campaign_id = 1 "
                     "ORDER BY run_index");
    while (st.Step()) {
      const auto key = std::make_tuple(st.Int(1), st.Text(2), st.Int(3));
      auto it = group_of.find(key);
      if (it == group_of.end()) {
        Group g;
        const auto si = static_cast<std::size_t>(st.Int(1));
        g.scenario = si < scenarios.size() ? scenarios[si].first : "?";
        g.vehicle = si < scenarios.size() ? scenarios[si].second : "?";
        g.controller = st.Text(2);
        g.grid_index = static_cast<std::size_t>(st.Int(3));
        it = group_of.emplace(key, s.groups.size()).first;
        first_run[s.groups.size()] = st.Int(0);
        s.groups.push_back(std::move(g));
      }
      Group& g = s.groups[it->second];
      ++g.runs;
      ++s.done;
      if (st.Text(4) == "reached_end") {
        run_group[st.Int(0)] = it->second;
      } else {
        ++g.failures;
        ++s.failures;
      }
    }
  }
  // The grid values of each group (from its first run).
  {
    db::Statement st(d.handle(), "SELECT position, value FROM run_values WHERE campaign_id = 1 AND run_index = ? ORDER BY position");
    for (std::size_t gi = 0; gi < s.groups.size(); ++gi) {
      st.Bind(1, first_run[gi]);
      while (st.Step()) {
        const auto j = static_cast<std::size_t>(st.Int(0));
        if (j < is_grid.size() && is_grid[j]) s.groups[gi].grid_values.emplace_back(s.parameters[j], st.Double(1));
      }
      st.Reset();
    }
  }
  // Metric values of the complete runs, in run-index order (the same sums whatever order the
  // runs were stored in).
  std::vector<std::vector<std::vector<double>>> values(s.groups.size(), std::vector<std::vector<double>>(metric_names.size()));
  std::vector<std::vector<bool>> present(s.groups.size(), std::vector<bool>(metric_names.size(), false));
  {
    db::Statement st(d.handle(), "SELECT run_index, name, value FROM metrics WHERE campaign_id = 1 ORDER BY run_index, name");
    while (st.Step()) {
      const auto it = run_group.find(st.Int(0));
      if (it == run_group.end()) continue;
      const auto mp = metric_pos.find(st.Text(1));
      if (mp == metric_pos.end()) continue;
      present[it->second][mp->second] = true;
      const double v = st.Double(2);
      if (!std::isnan(v)) values[it->second][mp->second].push_back(v);
    }
  }
  for (std::size_t gi = 0; gi < s.groups.size(); ++gi) {
    Group& g = s.groups[gi];
    g.failure_rate = g.runs ? static_cast<double>(g.failures) / static_cast<double>(g.runs) : kNaN;
    for (std::size_t m = 0; m < metric_names.size(); ++m) {
      if (present[gi][m]) g.metrics.push_back(Stats(metric_names[m].first, metric_names[m].second, values[gi][m]));
    }
  }
  return s;
}

std::string SummaryMarkdown(const Summary& s) {
  std::ostringstream os;
  os << "# Campaign " << s.name << "\n\n";
  os << "Campaign file " << s.campaign_file << ", uvtrack " << s.version << ". " << s.done << " of " << s.total
     << " runs stored";
  if (s.done < s.total) os << " (INCOMPLETE: run the same command again to resume)";
  os << ", " << s.failures << " did not reach their end. Started " << s.started_at;
  if (!s.ended_at.empty()) os << ", completed " << s.ended_at;
  os << " (UTC).\n\n";
  if (!s.parameters.empty()) {
    os << "Varied:";
    for (std::size_t j = 0; j < s.parameters.size(); ++j) os << (j ? ", " : " ") << "`" << s.parameters[j] << "`";
    os << ".\n\n";
  }
  os << "One row per controller × base scenario × grid point; sampled values and seeds are pooled. Statistics over "
        "the runs that reached their end and have the metric (n); failure = diverged, bound reached or error. "
        "std is the sample standard deviation, p5/median/p95 percentiles with linear interpolation. All metrics: "
        "summary.json.\n";
  std::vector<std::string> grid_names;
  if (!s.groups.empty()) {
    for (const auto& [path, v] : s.groups.front().grid_values) grid_names.push_back(path);
  }
  for (const std::string& metric : s.report_metrics) {
    std::string unit;
    bool any = false;
    for (const auto& g : s.groups) {
      for (const auto& m : g.metrics) {
        if (m.name == metric) {
          unit = m.unit;
          any = true;
        }
      }
    }
    os << "\n## " << metric << (any ? " (" + unit + ")" : "") << "\n\n";
    if (!any) {
      os << "No stored run has a metric called " << metric << " (docs/metrics.md lists the standard set).\n";
      continue;
    }
    std::vector<std::string> header = {"scenario", "vehicle", "controller"};
    for (const auto& n : grid_names) header.push_back(n);
    for (const char* h : {"runs", "failure rate", "n", "mean", "std", "median", "p5", "p95"}) header.push_back(h);
    output::TextTable t(header);
    for (const auto& g : s.groups) {
      std::vector<std::string> row = {g.scenario, g.vehicle, g.controller};
      for (const auto& [path, v] : g.grid_values) row.push_back(FormatNumber(v, 6));
      while (row.size() < 3 + grid_names.size()) row.push_back("-");
      row.push_back(std::to_string(g.runs));
      row.push_back(FormatNumberOr(g.failure_rate, 3, "n/a"));
      const MetricStats* ms = nullptr;
      for (const auto& m : g.metrics) {
        if (m.name == metric) ms = &m;
      }
      if (ms) {
        row.push_back(std::to_string(ms->n));
        for (double v : {ms->mean, ms->std, ms->median, ms->p5, ms->p95}) row.push_back(FormatNumberOr(v, 4, "n/a"));
      } else {
        for (int k = 0; k < 6; ++k) row.push_back(k == 0 ? "0" : "n/a");
      }
      t.AddRow(row);
    }
    os << t.AlignedMarkdown();
  }
  return os.str();
}

std::string SummaryJson(const Summary& s) {
  output::Json j = output::Json::Object();
  j.Set("name", s.name);
  j.Set("campaign_file", s.campaign_file);
  j.Set("uvtrack_version", s.version);
  j.Set("started_at", s.started_at);
  j.Set("ended_at", s.ended_at.empty() ? output::Json() : output::Json(s.ended_at));
  j.Set("total_runs", static_cast<unsigned long long>(s.total));
  j.Set("stored_runs", static_cast<unsigned long long>(s.done));
  j.Set("failed_runs", static_cast<unsigned long long>(s.failures));
  output::Json params = output::Json::Array();
  for (const auto& p : s.parameters) params.Push(p);
  j.Set("parameters", params);
  output::Json groups = output::Json::Array();
  for (const auto& g : s.groups) {
    output::Json o = output::Json::Object();
    o.Set("scenario", g.scenario);
    o.Set("vehicle", g.vehicle);
    o.Set("controller", g.controller);
    o.Set("grid_index", static_cast<unsigned long long>(g.grid_index));
    output::Json grid = output::Json::Object();
    for (const auto& [path, v] : g.grid_values) grid.Set(path, v);
    o.Set("grid", grid);
    o.Set("runs", static_cast<unsigned long long>(g.runs));
    o.Set("failures", static_cast<unsigned long long>(g.failures));
    o.Set("failure_rate", g.failure_rate);
    output::Json ms = output::Json::Object();
    for (const auto& m : g.metrics) {
      output::Json e = output::Json::Object();
      e.Set("unit", m.unit);
      e.Set("n", static_cast<unsigned long long>(m.n));
      e.Set("mean", m.mean);
      e.Set("std", m.std);
      e.Set("median", m.median);
      e.Set("p5", m.p5);
      e.Set("p95", m.p95);
      ms.Set(m.name, e);
    }
    o.Set("metrics", ms);
    groups.Push(o);
  }
  j.Set("groups", groups);
  return j.Dump(2) + "\n";
}

void WriteHtmlReport(const fs::path& out_dir, const Summary& s, bool plots) {
  std::string md = SummaryMarkdown(s);
  // What the page adds to summary.md: where the rest is (the Files section links every entry).
  md += "\n## Data\n\n- [campaign.sqlite](campaign.sqlite): every run, its values and metrics (docs/campaigns.md)\n"
        "- [summary.json](summary.json): the statistics of every metric, [summary.md](summary.md): this page's text\n";
  std::error_code ec;
  if (fs::is_directory(out_dir / "worst", ec)) md += "- [worst/](worst/): the logs of the worst runs (--keep-worst)\n";
  if (fs::is_directory(out_dir / "logs", ec)) md += "- [logs/](logs/): every run's log (--keep-logs)\n";
  output::HtmlReportOptions html;
  html.title = "uvtrack campaign " + s.name;
  html.render.base_dir = out_dir;
  html.render.cell_class = [](const output::HtmlCell& c) {
    if (c.column != "failure rate" || c.text.empty()) return std::string();
    return std::string(c.text == "0" ? "pass" : "fail");
  };
  html.figure_dirs = {"plots"};
  html.plots = plots;
  html.source_name = "summary.md";
  const fs::path tmp = out_dir / "report.html.tmp";
  output::WriteHtmlReport(tmp, md, html);
  output::MoveIntoPlace(tmp, out_dir / "report.html");
}

void WriteSummaryFiles(const fs::path& out_dir, const Summary& s) {
  WriteWhole(out_dir / "summary.md", SummaryMarkdown(s));
  WriteWhole(out_dir / "summary.json", SummaryJson(s));
}

}  // namespace uvtrack::campaign
