// The robustness matrix of a campaign (campaign.hpp, docs/campaigns.md "Summaries"): a gnuplot
// heat map of one metric's mean, rows controller × base scenario (vehicle), columns grid points.
#include <stdio.h>  // popen, pclose (POSIX)
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "uvtrack/campaign/campaign.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/output/staging.hpp"

namespace uvtrack::campaign {

namespace fs = std::filesystem;

namespace {

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

/// A gnuplot string literal (double quotes; backslash and quote escaped).
std::string GpString(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') q += '\\';
    q += ch;
  }
  return q + "\"";
}

}  // namespace

std::vector<fs::path> WriteRobustnessPlot(const fs::path& out_dir, const Summary& s, const std::string& metric) {
  // Rows: (scenario, controller) in group order; columns: the grid points in index order.
  std::vector<std::pair<std::string, std::string>> rows;
  std::map<std::size_t, std::string> columns;
  std::map<std::pair<std::size_t, std::size_t>, double> cell;  // (row, column) -> mean
  std::string unit;
  for (const auto& g : s.groups) {
    const std::pair<std::string, std::string> key{g.scenario, g.controller};
    auto it = std::find(rows.begin(), rows.end(), key);
    if (it == rows.end()) it = rows.insert(rows.end(), key);
    const auto r = static_cast<std::size_t>(it - rows.begin());
    std::string label;
    // The key path's last part (kp[0], fraction): the full paths are in summary.md.
    for (const auto& [path, v] : g.grid_values) {
      const std::string shown = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
      label += (label.empty() ? "" : ", ") + shown + " = " + FormatNumber(v, 4);
    }
    columns.emplace(g.grid_index, label.empty() ? std::string("all runs") : label);
    for (const auto& m : g.metrics) {
      if (m.name == metric) {
        cell[{r, g.grid_index}] = m.mean;
        unit = m.unit;
      }
    }
  }
  if (rows.empty() || cell.empty()) throw Error("robustness plot: no stored run has the metric " + metric);
  std::map<std::size_t, std::size_t> col_pos;
  for (const auto& [gi, label] : columns) col_pos.emplace(gi, col_pos.size());

  const fs::path dir = out_dir / "plots";
  fs::create_directories(dir);
  const std::string base = "robustness_" + metric;
  std::ostringstream data;
  data.precision(17);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (const auto& [gi, c] : col_pos) {
      const auto it = cell.find({r, gi});
      const double v = it == cell.end() ? std::nan("") : it->second;
      data << c << " " << r << " " << (std::isfinite(v) ? FormatNumber(v, 17) : std::string("NaN")) << "\n";
    }
    data << "\n";
  }
  output::WriteTextFile(dir / (base + ".dat"), data.str());

  // Row labels: controller / vehicle (scenario file's stem).
  std::vector<std::string> row_labels;
  std::size_t longest = 0;
  for (const auto& [scen, controller] : rows) {
    std::string vehicle;
    for (const auto& g : s.groups) {
      if (g.scenario == scen) vehicle = g.vehicle;
    }
    row_labels.push_back(controller + " / " + vehicle + " (" + fs::path(scen).stem().string() + ")");
    longest = std::max(longest, row_labels.back().size());
  }
  const std::size_t nc = col_pos.size(), nr = rows.size();
  const int width = static_cast<int>(std::min<std::size_t>(2400, 300 + 170 * nc + 7 * longest));
  const int height = static_cast<int>(std::min<std::size_t>(2400, 220 + 46 * nr));
  std::ostringstream gp;
  gp << "# " << s.name << ": mean " << metric << " per controller x scenario (rows) and grid point (columns)\n";
  gp << "# written by uvtrack campaign / campaign-report (src/campaign/plots.cpp)\n";
  gp << "set terminal pngcairo size " << width << "," << height << " noenhanced font 'Sans,10'\n";
  gp << "set output " << GpString(base + ".png") << "\n";
  gp << "set title " << GpString(s.name + ": mean " + metric + (unit.empty() ? "" : " (" + unit + ")")) << "\n";
  gp << "unset key\nset palette rgb 33,13,10\n";
  gp << "set xrange [-0.5:" << nc - 0.5 << "]\nset yrange [" << nr - 0.5 << ":-0.5]\n";
  gp << "set xtics rotate by -20 (";
  std::size_t k = 0;
  for (const auto& [gi, c] : col_pos) gp << (k++ ? ", " : "") << GpString(columns[gi]) << " " << c;
  gp << ")\nset ytics (";
  for (std::size_t r = 0; r < nr; ++r) gp << (r ? ", " : "") << GpString(row_labels[r]) << " " << r;
  gp << ")\nset lmargin " << longest + 2 << "\nset bmargin 8\n";
  // One filled box per cell (`with image` needs at least two rows and two columns).
  gp << "set style fill solid 1.0 noborder\n";
  gp << "plot " << GpString(base + ".dat")
     << " using 1:2:(0.5):(0.5):3 with boxxyerror fillcolor palette, '' using 1:2:(sprintf('%.3g', $3)) with labels\n";
  gp << "unset output\n";
  // The same figure as SVG (inlined by report.html, docs/reports.md).
  gp << "set terminal svg size " << width << "," << height << " noenhanced font 'Sans,10' background '#ffffff'\n";
  gp << "set output " << GpString(base + ".svg") << "\nreplot\nunset output\n";
  output::WriteTextFile(dir / (base + ".gp"), gp.str());

  const std::string cmd = "cd " + ShellQuote(dir.string()) + " && gnuplot " + ShellQuote(base + ".gp") + " 2>&1";
  std::fflush(nullptr);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw Error("cannot run gnuplot: " + std::string(std::strerror(errno)));
  std::string output;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
  const int st = pclose(p);
  const fs::path png = dir / (base + ".png"), svg = dir / (base + ".svg");
  std::error_code ec, ec_svg;
  if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0 || fs::file_size(png, ec) == 0 || ec ||
      fs::file_size(svg, ec_svg) == 0 || ec_svg) {
    throw Error("gnuplot failed on " + (dir / (base + ".gp")).string() + ": " + (output.empty() ? "no output" : output));
  }
  return {png, svg};
}

}  // namespace uvtrack::campaign
