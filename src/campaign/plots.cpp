// The figures of a campaign (campaign.hpp, docs/campaigns.md "Summaries"), by gnuplot: the
// robustness matrix (a heat map of one metric's mean, rows controller × base scenario (vehicle),
// columns grid points) and the distribution plot (a box plot of one metric per group).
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

/// Runs gnuplot on dir/base.gp; the figure is dir/base.png and dir/base.svg (both non-empty).
std::vector<fs::path> RunGnuplot(const fs::path& dir, const std::string& base) {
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

/// The start of a figure's script: what it draws, then the PNG terminal and output.
std::string ScriptHead(const std::string& what, int width, int height, const std::string& base) {
  return "# " + what + "\n# written by uvtrack campaign / campaign-report (src/campaign/plots.cpp)\n" +
         "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) +
         " noenhanced font 'Sans,10'\nset output " + GpString(base + ".png") + "\n";
}

/// The end of a figure's script: the PNG closed, the same figure again as SVG (inlined by
/// report.html, docs/reports.md).
std::string SvgTail(int width, int height, const std::string& base) {
  return "unset output\nset terminal svg size " + std::to_string(width) + "," + std::to_string(height) +
         " noenhanced font 'Sans,10' background '#ffffff'\nset output " + GpString(base + ".svg") +
         "\nreplot\nunset output\n";
}

/// "kp[0] = 30, fraction = 0.1": each grid value with its key path's last part (the full paths
/// are in summary.md); empty without grid parameters.
std::string GridLabel(const Group& g) {
  std::string label;
  for (const auto& [path, v] : g.grid_values) {
    const std::string shown = path.substr(path.rfind('.') == std::string::npos ? 0 : path.rfind('.') + 1);
    label += (label.empty() ? "" : ", ") + shown + " = " + FormatNumber(v, 4);
  }
  return label;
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
    const std::string label = GridLabel(g);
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
  gp << ScriptHead(s.name + ": mean " + metric + " per controller x scenario (rows) and grid point (columns)", width,
                   height, base);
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
  gp << SvgTail(width, height, base);
  output::WriteTextFile(dir / (base + ".gp"), gp.str());
  return RunGnuplot(dir, base);
}

std::vector<fs::path> WriteDistributionPlot(const fs::path& out_dir, const Summary& s, const std::string& metric) {
  // One box per group, in group order (scenario, controller, grid point as stored).
  struct Box {
    std::string label;
    const std::vector<double>* values;
  };
  std::vector<Box> boxes;
  std::string unit;
  std::size_t longest = 0;
  for (const auto& g : s.groups) {
    for (const auto& m : g.metrics) {
      if (m.name != metric || m.values.empty()) continue;
      std::string label = g.controller + " / " + g.vehicle;
      const std::string grid = GridLabel(g);
      if (!grid.empty()) label += ", " + grid;
      label += " (n = " + std::to_string(m.values.size()) + ")";
      longest = std::max(longest, label.size());
      boxes.push_back({label, &m.values});
      unit = m.unit;
    }
  }
  if (boxes.empty()) throw Error("distribution plot: no stored run has a value of the metric " + metric);

  const fs::path dir = out_dir / "plots";
  fs::create_directories(dir);
  const std::string base = "distribution_" + metric;
  std::ostringstream data;  // one gnuplot data block (index b) per box: one value per line, per run
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    if (b > 0) data << "\n\n";
    data << "# " << boxes[b].label << "\n";
    for (const double v : *boxes[b].values) data << FormatNumber(v, 17) << "\n";
  }
  output::WriteTextFile(dir / (base + ".dat"), data.str());

  const std::size_t nb = boxes.size();
  const int width = static_cast<int>(std::min<std::size_t>(2400, 360 + 70 * nb));
  const int height = static_cast<int>(std::min<std::size_t>(1600, 380 + 7 * longest));
  std::ostringstream gp;
  gp << ScriptHead(s.name + ": distribution of " + metric + " per controller x scenario x grid point", width, height,
                   base);
  gp << "set title " << GpString(s.name + ": " + metric + (unit.empty() ? "" : " (" + unit + ")") +
                                 " per group; box: quartiles, line: median, whiskers: 1.5 IQR") << "\n";
  gp << "unset key\nset grid ytics\n";
  gp << "set style boxplot outliers pointtype 7 range 1.5 labels off\n";
  gp << "set style fill solid 0.35 border -1\nset boxwidth 0.5\nset pointsize 0.5\n";
  gp << "set xrange [-0.6:" << nb - 0.4 << "]\n";
  // Vertical labels (reading downwards from the tic): a long label costs height, not width.
  gp << "set xtics rotate by -90 (";
  for (std::size_t b = 0; b < nb; ++b) gp << (b ? ", " : "") << GpString(boxes[b].label) << " " << b;
  gp << ")\nset bmargin " << 2 + longest / 2 << "\nset rmargin 4\nset lmargin 12\n";
  gp << "set ylabel " << GpString(metric + (unit.empty() ? "" : ", " + unit)) << "\n";
  // One box per data block, at x = its index (the labels are the xtics above).
  gp << "plot for [b=0:" << nb - 1 << "] " << GpString(base + ".dat")
     << " index b using (b):1:(0.5) with boxplot lc rgb '#3060a0'\n";
  gp << SvgTail(width, height, base);
  output::WriteTextFile(dir / (base + ".gp"), gp.str());
  return RunGnuplot(dir, base);
}

}  // namespace uvtrack::campaign
