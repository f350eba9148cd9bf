#include "uvtrack/output/plots.hpp"

#include <stdio.h>  // popen, pclose (POSIX)
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <future>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <thread>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/format.hpp"
#include "uvtrack/common/types.hpp"

namespace uvtrack::output {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------- quoting and formatting

// A gnuplot single-quoted string: no escapes are interpreted, a quote is doubled. Control
// characters (which cannot appear in a one-line script string) become spaces.
std::string Gp(std::string_view s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "''";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

// A POSIX shell single-quoted word.
std::string ShellQuote(std::string_view s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

// Plot data: 10 significant digits (far below a pixel), non-finite values as NaN (a gap).
void AppendPlotNumber(std::string* out, double v) {
  if (!std::isfinite(v)) {
    out->append("NaN");
    return;
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 10);
  UVTRACK_CHECK(r.ec == std::errc(), "to_chars failed");
  out->append(buf, r.ptr);
}

// Exact spelling for numbers in scripts (reference line values).
std::string ScriptNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  UVTRACK_CHECK(r.ec == std::errc(), "to_chars failed");
  return std::string(buf, r.ptr);
}

// Column names go into data-file headers ("name") and scripts ('name').
void CheckPlotColumnName(const std::string& name) {
  for (char c : name) {
    if (c == '"' || c == '\\' || c == '#' || static_cast<unsigned char>(c) < 0x20) {
      throw Error("log column '" + name + "' cannot be plotted: its name contains a quote, a backslash, '#' or a "
                  "control character");
    }
  }
}

void WriteTextFile(const fs::path& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw WriteError("cannot open " + path.string() + " for writing: " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    throw WriteError("cannot write " + path.string() + ": " + std::strerror(ok ? errno : err));
  }
}

// Whitespace-separated table with a header row of quoted column names (read by name in gnuplot).
void WriteDataFile(const fs::path& path, const std::vector<std::string>& names,
                   const std::vector<const std::vector<double>*>& cols, const std::vector<std::size_t>* rows) {
  std::string text;
  for (std::size_t k = 0; k < names.size(); ++k) {
    CheckPlotColumnName(names[k]);
    if (k) text += ' ';
    text += '"' + names[k] + '"';
  }
  text += '\n';
  const std::size_t n = rows ? rows->size() : (cols.empty() ? 0 : cols[0]->size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = rows ? (*rows)[i] : i;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      if (k) text += ' ';
      AppendPlotNumber(&text, (*cols[k])[r]);
    }
    text += '\n';
  }
  WriteTextFile(path, text);
}

void WriteLogDataFile(const fs::path& path, const sim::Log& log) {
  std::vector<const std::vector<double>*> cols;
  for (int c = 0; c < log.num_columns(); ++c) cols.push_back(&log.column(c));
  WriteDataFile(path, log.names(), cols, nullptr);
}

// ---------------------------------------------------------------- runs

struct Run {
  std::string label;
  const sim::Log* log;
  std::string base;  // "run<k>"
};

std::vector<Run> CheckRuns(const std::vector<PlotSeries>& runs) {
  if (runs.empty()) throw Error("nothing to plot: no runs given");
  std::vector<Run> out;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Run r{runs[k].label.empty() ? "run " + std::to_string(k + 1) : runs[k].label, runs[k].log,
          "run" + std::to_string(k + 1)};
    if (!r.log) throw Error("cannot plot run '" + r.label + "': it has no log");
    if (r.log->rows() == 0) throw Error("cannot plot run '" + r.label + "': its log is empty");
    out.push_back(std::move(r));
  }
  return out;
}

const std::vector<double>& Column(const Run& run, const std::string& name) {
  const int i = run.log->index(name);
  if (i < 0) throw Error("cannot plot run '" + run.label + "': its log has no column '" + name + "'");
  return run.log->column(i);
}

void CheckOptions(const PlotOptions& o) {
  if (o.width < 16 || o.height < 16) throw Error("plot size must be at least 16 x 16 px");
  if (o.max_points < 4) throw Error("plot max_points must be >= 4");
  if (!o.png && !o.svg) throw Error("no plot format selected (png and svg are both off)");
  if (o.gnuplot.empty()) throw Error("no gnuplot executable given");
  for (const auto& l : o.channel_limits) {
    if (l.min > l.max) throw Error("plot limits of actuator channel '" + l.channel + "' are inverted (min > max)");
  }
}

bool SameReference(const Run& a, const Run& b, const std::vector<std::string>& cols) {
  if (a.log->rows() != b.log->rows()) return false;
  std::vector<std::string> all = cols;
  all.push_back("t");
  for (const auto& c : all) {
    const auto& x = Column(a, c);
    const auto& y = Column(b, c);
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!(std::abs(x[i] - y[i]) <= 1e-9 * (1.0 + std::abs(x[i])))) return false;
    }
  }
  return true;
}

// Which runs' references are drawn: the first, and any run whose reference differs from all drawn.
std::vector<bool> DistinctReferences(const std::vector<Run>& runs, const std::vector<std::string>& cols) {
  std::vector<bool> drawn(runs.size(), false);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    bool same = false;
    for (std::size_t j = 0; j < i && !same; ++j) same = drawn[j] && SameReference(runs[i], runs[j], cols);
    drawn[i] = !same;
  }
  return drawn;
}

std::string ReferenceTitle(const std::vector<Run>& runs, const std::vector<bool>& drawn, std::size_t k) {
  const auto n = std::count(drawn.begin(), drawn.end(), true);
  return n > 1 ? "reference (" + runs[k].label + ")" : "reference";
}

// ---------------------------------------------------------------- script skeleton

constexpr int kNumColours = 7;
// The reference: black, dashed (given inline: `reset` in the figure body deletes line styles).
constexpr const char* kReferenceStyle = "lc rgb '#000000' lw 1.5 dt (6,4)";

std::string Preamble(std::string_view what, std::string_view base) {
  std::string s;
  s += "# uvtrack: " + std::string(what) + "\n";
  s += "# Written by uvtrack. Re-run from this directory with:  gnuplot " + std::string(base) + ".gp\n";
  s += "# Data: plotdata/*.dat, whitespace separated, first row = column names (SI units, radians),\n";
  s += "# thinned for plotting (see docs/outputs.md); the full log is log.csv.\n";
  s += "set encoding utf8\n";
  // Okabe-Ito colour-blind-safe palette without yellow; run k uses linetype k.
  static constexpr std::array<const char*, kNumColours> kColours = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                                   "#E69F00", "#56B4E9", "#882255"};
  for (int i = 0; i < kNumColours; ++i) {
    s += "set linetype " + std::to_string(i + 1) + " lc rgb '" + kColours[i] + "' lw 1.5 dt solid\n";
  }
  s += "set linetype cycle " + std::to_string(kNumColours) + "\n";
  s += "deg = 180.0 / pi\n";
  return s;
}

// Wraps `body` in a loop over the image formats; `body` must start with `reset`.
std::string FormatLoop(const PlotOptions& o, std::string_view base, const std::string& body) {
  std::string formats;
  if (o.png) formats += "png";
  if (o.svg) formats += formats.empty() ? "svg" : " svg";
  const std::string size = std::to_string(o.width) + "," + std::to_string(o.height);
  std::string s;
  // `gnuplot -e "formats='svg'" SCRIPT` draws one format; uvtrack runs one process per format.
  s += "if (!exists(\"formats\")) formats = \"" + formats + "\"\n";
  s += "do for [fmt in formats] {\n";
  s += "  if (fmt eq \"png\") {\n";
  s += "    set terminal pngcairo size " + size + " enhanced font 'Sans,11'\n";
  s += "    set output " + Gp(std::string(base) + ".png") + "\n";
  s += "  } else {\n";
  s += "    set terminal svg size " + size + " dynamic enhanced font 'Sans,11' background '#ffffff'\n";
  s += "    set output " + Gp(std::string(base) + ".svg") + "\n";
  s += "  }\n";
  s += body;
  s += "  unset output\n";
  s += "}\n";
  return s;
}

std::string FigureTitle(const PlotOptions& o, std::string_view what) {
  return o.title.empty() ? std::string(what) : o.title + ": " + std::string(what);
}

struct Curve {
  std::string spec;  // everything after the file: "using ... with ... title ..."
  std::string file;  // gnuplot expression of the data file
};

// The column names of every data file written for the figures, by the file's script expression
// ('plotdata/run1_velocities.dat'). The scripts address the columns by number (`using 1:5`):
// gnuplot 5.4 reads that about twice as fast as by name (`using 't':'u'`), with the same image
// (benchmarks/README.md). The files keep their header row for people (`set datafile
// columnheaders` in every script skips it).
class DataColumns {
 public:
  void Add(std::string file, std::vector<std::string> names) {
    const auto [it, added] = files_.emplace(file, names);
    if (!added && it->second != names) throw Error("internal: plot data file " + file + " written with other columns");
  }

  // "using 1:5", or "using 1:(column(5)*deg)" with `degrees` (the last column, in radians, drawn
  // in degrees). Throws when the file was not written or lacks a column: a script is never
  // written against data it does not have.
  std::string Using(const std::string& file, const std::vector<std::string>& columns, bool degrees = false) const {
    const auto it = files_.find(file);
    if (it == files_.end()) throw Error("internal: no plot data file " + file);
    std::string s = "using ";
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const auto at = std::find(it->second.begin(), it->second.end(), columns[i]);
      if (at == it->second.end()) throw Error("internal: plot data file " + file + " has no column " + columns[i]);
      const std::string n = std::to_string(at - it->second.begin() + 1);
      if (i) s += ':';
      s += degrees && i + 1 == columns.size() ? "(column(" + n + ")*deg)" : n;
    }
    return s;
  }

 private:
  std::map<std::string, std::vector<std::string>> files_;
};

std::string PlotCommand(const char* cmd, const std::vector<Curve>& curves) {
  std::string s = "  " + std::string(cmd) + " ";
  for (std::size_t i = 0; i < curves.size(); ++i) {
    if (i) s += ", \\\n      ";
    s += curves[i].file + " " + curves[i].spec;
  }
  s += "\n";
  return s;
}

int Style(std::size_t k) { return static_cast<int>(k % kNumColours) + 1; }

std::string Title(const std::string& t) { return "title " + Gp(t) + " noenhanced"; }

// Legend entries of the runs appear in the first panel of a grid only.
std::string PanelTitle(bool first_panel, const std::string& t) { return first_panel ? Title(t) : "notitle"; }

// A grid of time-series panels sharing the legend of the first panel.
struct Panel {
  std::string y_label;
  std::vector<Curve> curves;
  bool enhanced_label = true;  // false for user text (column names)
  std::string setup;           // gnuplot lines before this panel's plot (range, limit and window lines)
};

// The panel columns of a grid of `panels` panels (up to 16 panels: thrusters).
std::size_t GridColumns(std::size_t panels) { return panels <= 3 ? 1 : panels <= 8 ? 2 : panels <= 12 ? 3 : 4; }

// Rows per run in the data of a time-series figure of `grid_columns` panel columns: its panels
// are at most width / grid_columns wide, so max_points / grid_columns keeps two rows (a bucket's
// minimum and maximum) per pixel column of a panel at the default size.
std::size_t SeriesPoints(const PlotOptions& o, std::size_t grid_columns) {
  return std::max<std::size_t>(4, o.max_points / std::max<std::size_t>(1, grid_columns));
}

std::string PanelGrid(const std::string& title, const std::vector<Panel>& panels) {
  const int n = static_cast<int>(panels.size());
  const int cols = static_cast<int>(GridColumns(panels.size()));
  const int rows = (n + cols - 1) / cols;
  std::string s;
  s += "  reset\n";
  s += "  set datafile columnheaders\n";
  s += "  set grid\n";
  s += "  set key top right opaque box samplen 3 font ',9'\n";
  s += "  set offsets 0, 0, graph 0.05, graph 0.05\n";  // keep curves at a limit off the frame
  s += "  set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) + " title " + Gp(title) +
       " noenhanced\n";
  for (int i = 0; i < n; ++i) {
    s += "  # panel " + std::to_string(i + 1) + "\n";
    s += "  set ylabel " + Gp(panels[i].y_label) + (panels[i].enhanced_label ? "" : " noenhanced") + "\n";
    s += i + cols >= n ? "  set xlabel 't (s)'\n" : "  unset xlabel\n";
    const bool titled = std::any_of(panels[i].curves.begin(), panels[i].curves.end(),
                                    [](const Curve& c) { return c.spec.find(" title '") != std::string::npos; });
    s += titled ? "  set key\n" : "  unset key\n";
    s += panels[i].setup;
    s += PlotCommand("plot", panels[i].curves);
    if (!panels[i].setup.empty()) s += "  unset arrow\n  set autoscale y\n  set ytics autofreq\n";
  }
  s += "  unset multiplot\n";
  return s;
}

// ---------------------------------------------------------------- gnuplot

struct CommandResult {
  int status = -1;  // exit status, or -1 when not exited normally
  std::string output;
};

CommandResult RunShell(const std::string& command) {
  CommandResult res;
  std::fflush(nullptr);
  FILE* p = popen(command.c_str(), "r");
  if (!p) throw Error("cannot run '" + command + "': " + std::strerror(errno));
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) res.output.append(buf, n);
  const int st = pclose(p);
  if (st != -1 && WIFEXITED(st)) res.status = WEXITSTATUS(st);
  return res;
}

/// Why an image gnuplot wrote is not complete ("" when it is): missing, empty, a PNG without its
/// signature or final IEND chunk, an SVG without its closing tag (a truncated write).
std::string ImageProblem(const fs::path& img) {
  std::error_code ec;
  const auto size = fs::file_size(img, ec);
  if (ec) return "missing";
  if (size == 0) return "empty";
  std::FILE* f = std::fopen(img.c_str(), "rb");
  if (!f) return "unreadable";
  std::string head(16, '\0'), tail(64, '\0');
  const std::size_t nh = std::fread(head.data(), 1, head.size(), f);
  head.resize(nh);
  const long back = static_cast<long>(std::min<std::uintmax_t>(size, tail.size()));
  std::fseek(f, -back, SEEK_END);
  const std::size_t nt = std::fread(tail.data(), 1, static_cast<std::size_t>(back), f);
  tail.resize(nt);
  std::fclose(f);
  if (img.extension() == ".png") {
    static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
    static const std::string kIend("IEND\xae\x42\x60\x82", 8);
    if (head.compare(0, kSignature.size(), kSignature) != 0) return "not a PNG file";
    if (tail.size() < kIend.size() || tail.compare(tail.size() - kIend.size(), kIend.size(), kIend) != 0) {
      return "PNG truncated: no final IEND chunk";
    }
  } else if (img.extension() == ".svg") {
    const auto end = tail.find_last_not_of(" \t\r\n");
    const std::string body = end == std::string::npos ? std::string() : tail.substr(0, end + 1);
    if (body.size() < 6 || body.compare(body.size() - 6, 6, "</svg>") != 0) return "SVG truncated: no closing </svg>";
  }
  return "";
}

/// One image to draw: `script` (in `dir`) run for one format, and its estimated cost.
struct GnuplotJob {
  fs::path dir;
  std::string script;
  std::string format;  ///< "png" or "svg"
  fs::path image;
  double cost = 1.0;   ///< relative drawing time, for balancing the processes (GnuplotQueue)
};

/// Runs `jobs` (all in one folder) in one gnuplot process, a script after another
/// (`gnuplot -d -e "formats='png'" a.gp -e "formats='svg'" b.gp ...`: every script starts with
/// `reset` and sets its own line types and terminal, so it draws the same image as alone), and
/// checks their images. The error names the first script (GnuplotQueue runs a failed group's
/// scripts again one by one to name the one that fails).
void RunGnuplot(const PlotOptions& o, const std::vector<const GnuplotJob*>& jobs) {
  if (jobs.empty()) return;
  const fs::path& dir = jobs.front()->dir;
  std::string cmd = "cd " + ShellQuote(dir.string()) + " && " + ShellQuote(o.gnuplot) + " -d";
  for (const GnuplotJob* j : jobs) {
    if (j->dir != dir) throw Error("internal: one gnuplot process for two folders");
    cmd += " -e " + ShellQuote("formats='" + j->format + "'") + " " + ShellQuote(j->script);
  }
  const CommandResult r = RunShell(cmd + " 2>&1");
  // A file system that is full (or nearly) explains a failed or incomplete figure: that is a
  // failure to write the results, not a figure gnuplot cannot draw.
  const auto disk_full = [&] {
    std::error_code ec;
    const fs::space_info sp = fs::space(dir, ec);
    return !ec && sp.available < (std::uintmax_t{1} << 20);
  };
  if (r.status != 0) {
    const std::string what = "gnuplot failed on " + (dir / jobs.front()->script).string() + " (" +
                             (r.status < 0 ? std::string("killed or not run") : "exit status " + std::to_string(r.status)) +
                             "): " + (r.output.empty() ? std::string("no output") : r.output);
    if (disk_full()) throw WriteError(what + " (less than 1 MiB left on the file system of " + dir.string() + ")");
    throw Error(what);
  }
  for (const GnuplotJob* j : jobs) {
    const std::string problem = ImageProblem(j->image);
    if (!problem.empty()) {
      // gnuplot reported success, so the file itself is broken: never a complete-looking result.
      throw WriteError("gnuplot did not write " + j->image.string() + " completely (" + problem + ") from " +
                       (dir / j->script).string() + (disk_full() ? "; the file system is full" : "") +
                       (r.output.empty() ? std::string() : ": " + r.output));
    }
  }
}

std::vector<fs::path> Images(const PlotOptions& o, const fs::path& dir, std::string_view base) {
  std::vector<fs::path> v;
  if (o.png) v.push_back(dir / (std::string(base) + ".png"));
  if (o.svg) v.push_back(dir / (std::string(base) + ".svg"));
  return v;
}

void MakeDirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir / "plotdata", ec);
  if (ec) throw Error("cannot create plot directory " + (dir / "plotdata").string() + ": " + ec.message());
}

/// The images of one call, drawn once every script and data file is written, by plot_jobs
/// gnuplot processes at once (as many as cores by default). Starting gnuplot and its PNG
/// terminal costs about as much as drawing a figure, so a process draws several images one after
/// another (RunGnuplot) — but at most one SVG: gnuplot 5.4's svg terminal carries a colour
/// attribute from one image into the next of the same process (after a plot with an opaque key
/// the next image's first group says stroke="black" instead of "currentColor"), while PNG after
/// PNG, PNG after SVG and SVG after PNG were each checked byte-identical to the image drawn alone
/// (every pair of the 2000-s run's figures; OutputPlots.AGroupedProcessDrawsTheSameImagesAsOneEach).
/// So the images are the same whatever plot_jobs is. Grouping: the images longest first (by
/// estimated cost), a PNG to the least loaded of plot_jobs processes, an SVG to the least loaded
/// of those without one, or else a process of its own; the processes run longest first.
/// A failure is the first failed image's in the order they were queued, whatever the order they
/// finished in, so the error is the same as a serial run's.
class GnuplotQueue {
 public:
  explicit GnuplotQueue(const PlotOptions& o) : o_(o) {}

  /// `curves`: the data curves the script draws, for the cost estimate.
  void Add(const fs::path& dir, const std::string& script, const std::vector<fs::path>& images, std::size_t curves) {
    for (const auto& img : images) {
      const bool png = img.extension() == ".png";
      // Measured on the 2000-s run's figures: a PNG (pngcairo) costs about twice an SVG, and
      // both grow with the curves drawn (1200-2400 points each).
      jobs_.push_back({dir, script, png ? "png" : "svg", img, (png ? 2.0 : 1.0) * (2.0 + static_cast<double>(curves))});
    }
  }

  void Run() const {
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t width = std::min<std::size_t>(jobs_.size(), o_.plot_jobs > 0 ? o_.plot_jobs : hw);
    if (width == 0) return;
    std::vector<std::size_t> order(jobs_.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return jobs_[a].cost > jobs_[b].cost; });
    struct Group {
      std::vector<std::size_t> jobs;
      double load = 0.0;
      bool svg = false;
    };
    std::vector<Group> groups(width);
    for (std::size_t k : order) {
      const bool svg = jobs_[k].format == "svg";
      Group* least = nullptr;
      for (std::size_t g = 0; g < width; ++g) {
        if (svg && groups[g].svg) continue;
        if (least == nullptr || groups[g].load < least->load) least = &groups[g];
      }
      if (least == nullptr) least = &groups.emplace_back();
      least->jobs.push_back(k);
      least->load += jobs_[k].cost;
      least->svg = least->svg || svg;
    }
    std::erase_if(groups, [](const Group& g) { return g.jobs.empty(); });
    std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) { return a.load > b.load; });

    // A failed group is run again one image at a time up to the first that fails alone, whose
    // error is kept; the first kept error in queue order is thrown. (Were a group to fail only as
    // a whole, its own error is kept.)
    std::vector<std::exception_ptr> errors(jobs_.size());
    const auto draw = [&](std::vector<std::size_t> group) {
      std::sort(group.begin(), group.end());
      std::vector<const GnuplotJob*> batch;
      for (std::size_t k : group) batch.push_back(&jobs_[k]);
      try {
        RunGnuplot(o_, batch);
        return;
      } catch (...) {
        errors[group.front()] = std::current_exception();
      }
      if (group.size() == 1) return;
      for (std::size_t k : group) {
        try {
          RunGnuplot(o_, {&jobs_[k]});
        } catch (...) {
          errors[group.front()] = nullptr;
          errors[k] = std::current_exception();
          return;
        }
      }
    };
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
      for (std::size_t g = next++; g < groups.size(); g = next++) draw(groups[g].jobs);
    };
    const std::size_t threads = std::min(width, groups.size());
    if (threads <= 1) {
      work();
    } else {
      std::vector<std::thread> pool;
      for (std::size_t w = 0; w < threads; ++w) pool.emplace_back(work);
      for (auto& t : pool) t.join();
    }
    for (const auto& e : errors) {
      if (e) std::rethrow_exception(e);
    }
  }

 private:
  const PlotOptions& o_;
  std::vector<GnuplotJob> jobs_;
};

// Writes <base>.gp, queues its images (one per format), appends them to `out`.
void Render(const PlotOptions& o, const fs::path& dir, std::string_view base, std::string_view what,
            const std::string& body, GnuplotQueue* queue, std::vector<fs::path>* out) {
  const std::string script = std::string(base) + ".gp";
  WriteTextFile(dir / script, Preamble(what, base) + FormatLoop(o, base, body));
  const auto images = Images(o, dir, base);
  std::size_t curves = 0;
  for (auto at = body.find("'plotdata/"); at != std::string::npos; at = body.find("'plotdata/", at + 1)) ++curves;
  queue->Add(dir, script, images, curves);
  out->insert(out->end(), images.begin(), images.end());
}

std::string DataFile(const Run& r, std::string_view suffix) {
  return Gp("plotdata/" + r.base + "_" + std::string(suffix) + ".dat");
}

// ---------------------------------------------------------------- figures

const std::vector<std::string> kPathColumns = {"x", "y", "z", "ref.x", "ref.y", "ref.z"};
const std::vector<std::string> kRefPosition = {"ref.x", "ref.y", "ref.z"};

std::vector<std::string> Prefixed(std::string_view prefix, const std::array<std::string_view, 6>& names) {
  std::vector<std::string> v;
  for (auto n : names) v.push_back(std::string(prefix) + std::string(n));
  return v;
}

std::string PathBody(const PlotOptions& o, Figure f, const std::vector<Run>& runs, const std::vector<bool>& refs,
                     const DataColumns& data) {
  std::string s = "  reset\n  set datafile columnheaders\n  set grid\n  set key outside right top box\n";
  std::vector<Curve> curves;
  if (f == Figure::kPath3d) {
    s += "  set title " + Gp(FigureTitle(o, "3-D path (NED, depth down)")) + " noenhanced\n";
    s += "  set xlabel 'East y (m)'\n  set ylabel 'North x (m)'\n";
    s += "  set zlabel 'Depth z (m, down)' rotate parallel\n";
    s += "  set zrange [*:*] reverse\n";
    s += "  set view 60, 30\n  set view equal xy\n  set xyplane relative 0\n";
  } else if (f == Figure::kPathXy) {
    s += "  set title " + Gp(FigureTitle(o, "path, horizontal projection (map view)")) + " noenhanced\n";
    s += "  set xlabel 'East y (m)'\n  set ylabel 'North x (m)'\n  set size ratio -1\n";
  } else {
    s += "  set title " + Gp(FigureTitle(o, "path, vertical projection (depth down)")) + " noenhanced\n";
    s += "  set xlabel 'North x (m)'\n  set ylabel 'Depth z (m, down)'\n  set yrange [*:*] reverse\n";
  }
  auto using_cols = [&](const std::string& file, const std::string& p) {
    if (f == Figure::kPath3d) return data.Using(file, {p + "y", p + "x", p + "z"});
    if (f == Figure::kPathXy) return data.Using(file, {p + "y", p + "x"});
    return data.Using(file, {p + "x", p + "z"});
  };
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string file = DataFile(runs[k], "path");
    const std::string ls = std::to_string(Style(k));
    curves.push_back({using_cols(file, "") + " with lines lt " + ls + " " + Title(runs[k].label), file});
    curves.push_back({using_cols(file, "") + " every ::0::0 with points lt " + ls + " pt 7 ps 1.2 notitle", file});
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (!refs[k]) continue;
    const std::string file = DataFile(runs[k], "path");
    curves.push_back({using_cols(file, "ref.") + " with lines " + std::string(kReferenceStyle) + " " +
                          Title(ReferenceTitle(runs, refs, k)),
                      file});
  }
  s += "  # start points are marked with a dot\n";
  s += PlotCommand(f == Figure::kPath3d ? "splot" : "plot", curves);
  return s;
}

// One panel per quantity, one curve per run (plus references / commanded values).
struct SeriesSpec {
  std::string column;   // log column
  std::string y_label;  // enhanced text with unit
  bool degrees = false;
  std::string ref_column;  // drawn as the reference when not empty
  std::string cmd_column;  // drawn dashed in the run's colour when not empty
  std::string setup;       // extra gnuplot lines for this panel (y range, limit lines)
};

// Overlaid runs: the first is drawn widest so that a later run on top of it (e.g. a sign() run
// over a tanh run) never hides it completely.
std::string Width(std::size_t k, std::size_t n) {
  const double w = n > 1 ? 1.2 + 1.8 * static_cast<double>(n - 1 - k) / static_cast<double>(n - 1) : 1.5;
  return " lw " + FormatNumber(w, 3);
}

// A horizontal line across the panel at y = v (first axis units).
std::string HorizontalLine(double v, const char* style) {
  return "  set arrow from graph 0, first " + FormatNumber(v, 10) + " to graph 1, first " + FormatNumber(v, 10) +
         " nohead front " + style + "\n";
}

// Vertical lines at the metric window's ends, when they fall inside the plotted time span.
std::string WindowLines(const PlotOptions& o, const std::vector<Run>& runs) {
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  for (const auto& r : runs) {
    const auto& t = r.log->column("t");
    if (t.empty()) continue;
    t0 = std::min(t0, t.front());
    t1 = std::max(t1, t.back());
  }
  std::string s;
  for (double w : {o.window_from, o.window_to}) {
    if (std::isfinite(w) && w > t0 && w < t1) {
      s += "  set arrow from first " + FormatNumber(w, 10) + ", graph 0 to first " + FormatNumber(w, 10) +
           ", graph 1 nohead back lc rgb '#888888' lw 1 dt (2,3)\n";
    }
  }
  return s;
}

// The columns of each run's data file, for figures that a run may take part in only partly or
// not at all (actuators, current): a run is drawn on a panel only when its file has the panel's
// column. Null: every run has every column.
using Available = std::vector<std::vector<std::string>>;

bool Has(const Available* available, std::size_t k, const std::string& column) {
  if (!available) return true;
  const auto& v = (*available)[k];
  return std::find(v.begin(), v.end(), column) != v.end();
}

std::vector<Panel> SeriesPanels(std::string_view data, const DataColumns& files, const std::vector<SeriesSpec>& specs,
                                const std::vector<Run>& runs, const std::vector<bool>& refs, const std::string& window,
                                const Available* available = nullptr) {
  std::vector<Panel> panels;
  // A run's legend entries go into the first panel that draws it (the first panel, unless the
  // run lacks that panel's column).
  std::vector<bool> in_legend(runs.size(), false);
  for (const auto& sp : specs) {
    const bool first = panels.empty();
    Panel p{sp.y_label, {}, true, sp.setup + window};
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (!Has(available, k, sp.column)) continue;
      const bool titled = !in_legend[k];
      in_legend[k] = true;
      const std::string file = DataFile(runs[k], data);
      const auto using_col = [&](const std::string& c) { return files.Using(file, {"t", c}, sp.degrees); };
      const std::string lt = std::to_string(Style(k)) + Width(k, runs.size());
      if (sp.cmd_column.empty()) {
        p.curves.push_back({using_col(sp.column) + " with lines lt " + lt + " " + PanelTitle(titled, runs[k].label), file});
      } else {
        p.curves.push_back(
            {using_col(sp.column) + " with lines lt " + lt + " " + PanelTitle(titled, runs[k].label + " applied"), file});
        if (!Has(available, k, sp.cmd_column)) continue;
        p.curves.push_back({using_col(sp.cmd_column) + " with lines lt " + lt + " dt (6,4) " +
                                PanelTitle(titled, runs[k].label + " commanded"),
                            file});
      }
    }
    if (!sp.ref_column.empty()) {
      for (std::size_t k = 0; k < runs.size(); ++k) {
        if (!refs[k]) continue;
        const std::string file = DataFile(runs[k], data);
        p.curves.push_back({files.Using(file, {"t", sp.ref_column}, sp.degrees) + " with lines " +
                                std::string(kReferenceStyle) + " " + PanelTitle(first, ReferenceTitle(runs, refs, k)),
                            file});
      }
    }
    panels.push_back(std::move(p));
  }
  return panels;
}

std::string SeriesBody(std::string_view data, const DataColumns& files, const std::string& title,
                       const std::vector<SeriesSpec>& specs, const std::vector<Run>& runs,
                       const std::vector<bool>& refs, const std::string& window = {}) {
  return PanelGrid(title, SeriesPanels(data, files, specs, runs, refs, window));
}

bool IsPath(Figure f) { return f == Figure::kPath3d || f == Figure::kPathXy || f == Figure::kPathXz; }

// A panel's y range spanning the finite values [lo, hi] and the finite limits lim_lo, lim_hi,
// which are drawn as red dotted lines.
std::string LimitedRange(double lo, double hi, double lim_lo, double lim_hi) {
  std::string s;
  for (double lim : {lim_lo, lim_hi}) {
    if (!std::isfinite(lim)) continue;
    lo = std::min(lo, lim);
    hi = std::max(hi, lim);
    s += HorizontalLine(lim, "lc rgb '#d62728' lw 1.2 dt (1,2)");
  }
  if (!(lo <= hi)) return s;  // no finite value and no limit
  const double pad = hi > lo ? 0.08 * (hi - lo) : std::max(1.0, 0.1 * std::abs(hi));
  s += "  set yrange [" + FormatNumber(lo - pad, 10) + ":" + FormatNumber(hi + pad, 10) + "]\n";
  return s;
}

// The control-input panel of DOF i: its y range spans the applied force of every run and the
// finite actuation limits (drawn as red dotted lines), so a commanded spike far beyond what the
// actuators deliver does not flatten the applied force (it is cut off at the range).
std::string InputPanelSetup(const PlotOptions& o, const std::vector<Run>& runs, int i) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& r : runs) {
    for (double v : r.log->column("tau." + std::string(kTauNames[static_cast<std::size_t>(i)]))) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return LimitedRange(lo, hi, o.tau_min[static_cast<std::size_t>(i)], o.tau_max[static_cast<std::size_t>(i)]);
}

// ---------------------------------------------------------------- actuators figure

constexpr std::string_view kCommandSuffix = ".cmd";

int DofIndex(std::string_view name) {
  for (std::size_t i = 0; i < kTauNames.size(); ++i) {
    if (kTauNames[i] == name) return static_cast<int>(i);
  }
  return -1;
}

// The actuator channels of a log (columns act.<name>), without the prefix, in log order.
std::vector<std::string> ActuatorChannels(const sim::Log& log) {
  std::vector<std::string> v;
  for (const auto& name : log.names()) {
    if (name.starts_with("act.") && name.size() > 4) v.push_back(name.substr(4));
  }
  return v;
}

// "<name>.cmd" next to a channel "<name>" is that channel's held command (thrusters with
// propeller-speed dynamics or a reversal gate); it is drawn dashed on the channel's panel.
bool IsCommandChannel(const sim::Log& log, const std::string& channel) {
  return channel.ends_with(kCommandSuffix) &&
         log.has("act." + channel.substr(0, channel.size() - kCommandSuffix.size()));
}

// The generalized-force actuation's channels are the applied force of the actuated DOFs: the
// same numbers as tau.<DOF>, already on control_inputs.
bool CopiesTau(const sim::Log& log, const std::string& channel) {
  if (DofIndex(channel) < 0 || !log.has("tau." + channel)) return false;
  return log.column("act." + channel) == log.column("tau." + channel);
}

// Thrusters' channels are thrusts (N); channels named after a DOF are its force or moment.
std::string ChannelUnit(const std::string& channel) {
  const int i = DofIndex(channel);
  return i >= 3 ? "N m" : "N";
}

struct ActuatorPlan {
  std::vector<std::string> panels;  // channels drawn, one panel each, in the order first seen
  std::vector<bool> commanded;      // per panel: some run logs its "<name>.cmd"
  Available columns;                // per run: the act.* columns of its data file (empty: none)
};

// The panels of the actuators figure: every channel of the runs that log channels other than
// copies of tau.* (a run with none is left out). No panels: the figure is not drawn.
ActuatorPlan PlanActuators(const std::vector<Run>& runs) {
  ActuatorPlan plan;
  for (const auto& r : runs) {
    const auto channels = ActuatorChannels(*r.log);
    std::vector<std::string> cols;
    const bool own = std::any_of(channels.begin(), channels.end(),
                                 [&](const std::string& c) { return !CopiesTau(*r.log, c); });
    if (own) {
      for (const auto& c : channels) {
        CheckPlotColumnName("act." + c);
        cols.push_back("act." + c);
        const bool cmd = IsCommandChannel(*r.log, c);
        const std::string base = cmd ? c.substr(0, c.size() - kCommandSuffix.size()) : c;
        const auto at = std::find(plan.panels.begin(), plan.panels.end(), base);
        const auto i = static_cast<std::size_t>(at - plan.panels.begin());
        if (at == plan.panels.end()) {
          plan.panels.push_back(base);
          plan.commanded.push_back(false);
        }
        if (cmd) plan.commanded[i] = true;
      }
    }
    plan.columns.push_back(std::move(cols));
  }
  return plan;
}

const ChannelLimits* FindLimits(const PlotOptions& o, const std::string& channel) {
  for (const auto& l : o.channel_limits) {
    if (l.channel == channel) return &l;
  }
  return nullptr;
}

// An actuator panel's y range spans the applied values of every run, the held commands (cut off
// at the limits) and the channel's finite limits (drawn red dotted), as on control_inputs.
std::string ActuatorPanelSetup(const PlotOptions& o, const std::vector<Run>& runs, const ActuatorPlan& plan,
                               std::size_t i) {
  const std::string& channel = plan.panels[i];
  const ChannelLimits* lim = FindLimits(o, channel);
  const double lmin = lim ? lim->min : -std::numeric_limits<double>::infinity();
  const double lmax = lim ? lim->max : std::numeric_limits<double>::infinity();
  const std::string applied = "act." + channel, command = applied + std::string(kCommandSuffix);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    for (const std::string* c : {&applied, &command}) {
      if (!Has(&plan.columns, k, *c)) continue;
      const bool cmd = c == &command;
      for (double v : runs[k].log->column(*c)) {
        if (!std::isfinite(v)) continue;
        if (cmd) v = std::max(lmin, std::min(lmax, v));
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  return LimitedRange(lo, hi, lmin, lmax);
}

std::string ActuatorsBody(const PlotOptions& o, const std::vector<Run>& runs, const ActuatorPlan& plan,
                          const DataColumns& files, const std::string& window) {
  std::vector<SeriesSpec> specs;
  for (std::size_t i = 0; i < plan.panels.size(); ++i) {
    const std::string& c = plan.panels[i];
    specs.push_back({"act." + c, c + " (" + ChannelUnit(c) + ")", false, "",
                     plan.commanded[i] ? "act." + c + std::string(kCommandSuffix) : "",
                     ActuatorPanelSetup(o, runs, plan, i)});
  }
  auto panels = SeriesPanels("actuators", files, specs, runs, {}, window, &plan.columns);
  for (auto& p : panels) p.enhanced_label = false;  // channel names are user text (T1, surge_port, ...)
  const bool commanded = std::find(plan.commanded.begin(), plan.commanded.end(), true) != plan.commanded.end();
  return PanelGrid(FigureTitle(o, commanded ? "actuator channels (solid: applied, dashed: held command)"
                                            : "actuator channels (applied)"),
                   panels);
}

// ---------------------------------------------------------------- current figure

const std::vector<std::string> kCurrentColumns = {"current.n", "current.e", "current.d"};
// Derived columns of the current's data file: |v_c| and the horizontal direction it flows
// towards (degrees from north, clockwise; NaN in still horizontal water).
const std::vector<std::string> kCurrentDerived = {"current.speed", "current.direction"};

bool HasCurrent(const sim::Log& log) {
  return std::all_of(kCurrentColumns.begin(), kCurrentColumns.end(), [&](const auto& c) { return log.has(c); });
}

struct CurrentPlan {
  bool compass = true;          // direction in [0, 360) (else (-180, 180]: fewer wraps)
  std::vector<sim::Log> data;   // per run: t, current.*, derived, thinned; no rows: not drawn
  Available columns;            // per run: the columns of its data file
};

// Drawn when some run's current is non-zero somewhere: a figure of zeros (still water, the
// default) would only repeat the scenario.
bool CurrentShown(const std::vector<Run>& runs) {
  for (const auto& r : runs) {
    if (!HasCurrent(*r.log)) continue;
    for (const auto& c : kCurrentColumns) {
      for (double v : r.log->column(c)) {
        if (v != 0.0) return true;
      }
    }
  }
  return false;
}

// Wraps of a direction series in degrees from a cut: consecutive finite values more than 180
// apart.
std::size_t Wraps(const std::vector<double>& deg) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < deg.size(); ++i) {
    if (std::isfinite(deg[i - 1]) && std::isfinite(deg[i]) && std::abs(deg[i] - deg[i - 1]) > 180.0) ++n;
  }
  return n;
}

CurrentPlan PlanCurrent(const std::vector<Run>& runs, std::size_t max_points) {
  CurrentPlan plan;
  std::vector<std::vector<double>> signed_deg(runs.size()), compass_deg(runs.size());
  std::size_t wraps_signed = 0, wraps_compass = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const sim::Log& log = *runs[k].log;
    if (!HasCurrent(log)) continue;
    const auto& n = log.column("current.n");
    const auto& e = log.column("current.e");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const double h = std::hypot(n[i], e[i]);
      const double d = h > 0.0 ? std::atan2(e[i], n[i]) * 180.0 / std::numbers::pi
                               : std::numeric_limits<double>::quiet_NaN();
      signed_deg[k].push_back(d);
      compass_deg[k].push_back(d < 0.0 ? d + 360.0 : d);
    }
    wraps_signed += Wraps(signed_deg[k]);
    wraps_compass += Wraps(compass_deg[k]);
  }
  plan.compass = wraps_compass <= wraps_signed;
  std::vector<std::string> cols = kCurrentColumns;
  cols.insert(cols.end(), kCurrentDerived.begin(), kCurrentDerived.end());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const sim::Log& log = *runs[k].log;
    if (!HasCurrent(log)) {
      plan.data.emplace_back();
      plan.columns.emplace_back();
      continue;
    }
    const auto& n = log.column("current.n");
    const auto& e = log.column("current.e");
    const auto& d = log.column("current.d");
    std::vector<double> speed(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) speed[i] = std::hypot(n[i], e[i], d[i]);
    const sim::Log derived = sim::Log::FromColumns(
        {"t", cols[0], cols[1], cols[2], cols[3], cols[4]},
        {log.column("t"), n, e, d, std::move(speed), std::move(plan.compass ? compass_deg[k] : signed_deg[k])});
    plan.data.push_back(ThinEnvelope(derived, cols, max_points));
    plan.columns.push_back(cols);
  }
  return plan;
}

std::string CurrentBody(const PlotOptions& o, const std::vector<Run>& runs, const CurrentPlan& plan,
                        const DataColumns& files, const std::string& window, std::size_t* panels) {
  // A component that is zero in every run (the vertical one, usually) is left out, as a DOF on
  // control_inputs; so is the direction when the horizontal current is zero throughout.
  const auto drawn = [&](const std::string& column, bool finite) {
    for (const auto& d : plan.data) {
      if (d.rows() == 0) continue;
      for (double v : d.column(column)) {
        if (finite ? std::isfinite(v) : v != 0.0) return true;
      }
    }
    return false;
  };
  // Components and speed include zero, so a constant current reads as its size.
  const std::string zero = "  set yrange [*<0:0<*]\n";
  const std::vector<SeriesSpec> components = {{"current.n", "north v_{c,n} (m/s)", false, "", "", zero},
                                              {"current.e", "east v_{c,e} (m/s)", false, "", "", zero},
                                              {"current.d", "down v_{c,d} (m/s)", false, "", "", zero}};
  std::vector<SeriesSpec> left, right;
  for (const auto& c : components) {
    if (drawn(c.column, false)) left.push_back(c);
  }
  right.push_back({"current.speed", "speed |v_c| (m/s)", false, "", "", "  set yrange [0:*]\n"});
  if (drawn("current.direction", true)) {
    right.push_back({"current.direction", "flows towards (°)", false, "", "",
                     plan.compass ? "  set yrange [0:360]\n  set ytics (\"0 N\" 0, \"90 E\" 90, \"180 S\" 180, "
                                    "\"270 W\" 270, \"360 N\" 360)\n"
                                  : "  set yrange [-180:180]\n  set ytics (\"-180 S\" -180, \"-90 W\" -90, \"0 N\" 0, "
                                    "\"90 E\" 90, \"180 S\" 180)\n"});
  }
  // Row-major grid of two columns: the NED components left, speed and direction right.
  std::vector<SeriesSpec> specs;
  for (std::size_t i = 0; i < std::max(left.size(), right.size()); ++i) {
    if (i < left.size()) specs.push_back(left[i]);
    if (i < right.size()) specs.push_back(right[i]);
  }
  *panels = specs.size();
  return PanelGrid(FigureTitle(o, "water current (NED)"), SeriesPanels("current", files, specs, runs, {}, window, &plan.columns));
}

std::vector<std::string> SeriesColumns(Figure f) {
  switch (f) {
    case Figure::kPositionErrors: return {"err.x", "err.y", "err.z", "err.pos"};
    case Figure::kAttitudeErrors: return {"err.phi", "err.theta", "err.psi"};
    case Figure::kControlInputs: {
      auto v = Prefixed("tau.", kTauNames);
      const auto c = Prefixed("tau_cmd.", kTauNames);
      v.insert(v.end(), c.begin(), c.end());
      return v;
    }
    case Figure::kVelocities: {
      std::vector<std::string> v(kNuNames.begin(), kNuNames.end());
      const auto r = Prefixed("ref.", kNuNames);
      v.insert(v.end(), r.begin(), r.end());
      return v;
    }
    default: return {};
  }
}

bool AnyNonZero(const std::vector<Run>& runs, const std::string& col) {
  for (const auto& r : runs) {
    for (double v : Column(r, col)) {
      if (v != 0.0) return true;
    }
  }
  return false;
}

}  // namespace

// ---------------------------------------------------------------- public

std::string_view ToString(Figure f) {
  switch (f) {
    case Figure::kPath3d: return "path3d";
    case Figure::kPathXy: return "path_xy";
    case Figure::kPathXz: return "path_xz";
    case Figure::kPositionErrors: return "position_errors";
    case Figure::kAttitudeErrors: return "attitude_errors";
    case Figure::kControlInputs: return "control_inputs";
    case Figure::kVelocities: return "velocities";
    case Figure::kActuators: return "actuators";
    case Figure::kCurrent: return "current";
  }
  return "unknown";
}

std::vector<Figure> AllFigures() {
  return {Figure::kPath3d,         Figure::kPathXy,        Figure::kPathXz,     Figure::kPositionErrors,
          Figure::kAttitudeErrors, Figure::kControlInputs, Figure::kVelocities, Figure::kActuators,
          Figure::kCurrent};
}

Figure ParseFigure(std::string_view name) {
  std::string valid;
  for (Figure f : AllFigures()) {
    if (ToString(f) == name) return f;
    valid += (valid.empty() ? "" : ", ") + std::string(ToString(f));
  }
  throw Error("unknown figure '" + std::string(name) + "' (valid: " + valid + ")");
}

namespace {

// The answer per executable, computed once (by the first caller, or in the background after
// PrefetchGnuplotCheck).
std::shared_future<bool> GnuplotCheck(const std::string& gnuplot, std::launch policy) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_future<bool>> checks;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto it = checks.find(gnuplot);
  if (it != checks.end()) return it->second;
  std::shared_future<bool> f = std::async(policy, [gnuplot] {
                                 if (gnuplot.empty()) return false;
                                 const CommandResult r = RunShell(ShellQuote(gnuplot) + " -d -e " +
                                                                  ShellQuote("set terminal pngcairo; set terminal svg") +
                                                                  " 2>&1");
                                 return r.status == 0;
                               }).share();
  checks.emplace(gnuplot, f);
  return f;
}

}  // namespace

bool GnuplotAvailable(const std::string& gnuplot) {
  try {
    return GnuplotCheck(gnuplot, std::launch::deferred).get();
  } catch (const std::exception&) {
    return false;  // popen could not start a shell: no gnuplot for us
  }
}

void PrefetchGnuplotCheck(const std::string& gnuplot) {
  try {
    GnuplotCheck(gnuplot, std::launch::async);
  } catch (const std::system_error&) {
    // no thread to spare: GnuplotAvailable checks when asked
  }
}

std::vector<std::size_t> StrideRows(std::size_t n, std::size_t max_points) {
  if (max_points < 2) throw Error("StrideRows: max_points must be >= 2");
  std::vector<std::size_t> rows;
  if (n == 0) return rows;
  if (n <= max_points) {
    for (std::size_t i = 0; i < n; ++i) rows.push_back(i);
    return rows;
  }
  // k = ceil((n - 1) / (max_points - 1)) gives at most max_points rows including the last one.
  const std::size_t k = (n - 1 + max_points - 2) / (max_points - 1);
  for (std::size_t i = 0; i < n; i += k) rows.push_back(i);
  if (rows.back() != n - 1) {
    if (rows.size() == max_points) rows.back() = n - 1;
    else rows.push_back(n - 1);
  }
  return rows;
}

sim::Log ThinEnvelope(const sim::Log& log, const std::vector<std::string>& columns, std::size_t max_points) {
  if (max_points < 4) throw Error("ThinEnvelope: max_points must be >= 4");
  std::vector<std::string> names = {"t"};
  std::vector<const std::vector<double>*> src = {&log.column("t")};
  for (const auto& c : columns) {
    if (c == "t") continue;
    if (std::find(names.begin(), names.end(), c) != names.end()) throw Error("ThinEnvelope: column '" + c + "' twice");
    names.push_back(c);
    src.push_back(&log.column(c));
  }
  const std::size_t n = log.rows();
  std::vector<std::vector<double>> out(names.size());
  if (n <= max_points) {
    for (std::size_t k = 0; k < src.size(); ++k) out[k] = *src[k];
    return sim::Log::FromColumns(std::move(names), std::move(out));
  }
  const std::size_t buckets = max_points / 2;
  const std::size_t b = (n + buckets - 1) / buckets;
  const auto& t = *src[0];
  for (std::size_t start = 0; start < n; start += b) {
    const std::size_t end = std::min(start + b, n);
    if (end - start == 1) {
      for (std::size_t k = 0; k < src.size(); ++k) out[k].push_back((*src[k])[start]);
      continue;
    }
    out[0].push_back(t[start]);
    out[0].push_back(t[end - 1]);
    for (std::size_t k = 1; k < src.size(); ++k) {
      const auto& v = *src[k];
      std::size_t imin = start, imax = start;
      bool nan = false;
      for (std::size_t i = start; i < end; ++i) {
        if (std::isnan(v[i])) {
          nan = true;
          break;
        }
        if (v[i] < v[imin]) imin = i;
        if (v[i] > v[imax]) imax = i;
      }
      if (nan) {
        out[k].push_back(std::numeric_limits<double>::quiet_NaN());
        out[k].push_back(std::numeric_limits<double>::quiet_NaN());
      } else {
        out[k].push_back(v[std::min(imin, imax)]);
        out[k].push_back(v[std::max(imin, imax)]);
      }
    }
  }
  return sim::Log::FromColumns(std::move(names), std::move(out));
}

std::vector<fs::path> WritePlots(const std::vector<PlotSeries>& series, const fs::path& dir,
                                 const PlotOptions& options) {
  CheckOptions(options);
  const std::vector<Run> runs = CheckRuns(series);
  std::set<Figure> figs(options.figures.begin(), options.figures.end());
  if (figs.empty()) return {};
  // Figures drawn only where their data exists; otherwise skipped, not an error.
  ActuatorPlan actuators;
  if (figs.contains(Figure::kActuators)) {
    actuators = PlanActuators(runs);
    if (actuators.panels.empty()) figs.erase(Figure::kActuators);
  }
  CurrentPlan current;
  if (figs.contains(Figure::kCurrent)) {
    if (CurrentShown(runs)) current = PlanCurrent(runs, options.max_points);
    else figs.erase(Figure::kCurrent);
  }
  if (figs.empty()) return {};

  // Columns each run's data files need; checked before anything is written.
  bool need_path = false;
  std::vector<std::string> series_cols;
  for (Figure f : figs) {
    if (IsPath(f)) need_path = true;
    for (auto& c : SeriesColumns(f)) series_cols.push_back(std::move(c));
  }
  for (const auto& r : runs) {
    Column(r, "t");
    if (need_path) {
      for (const auto& c : kPathColumns) Column(r, c);
    }
    for (const auto& c : series_cols) Column(r, c);
  }

  // The data files' columns first (the scripts address them by number), their rows after the
  // figures' layouts are known (SeriesPoints).
  DataColumns files;
  const auto names_of = [](const std::vector<std::string>& cols) {
    std::vector<std::string> names = {"t"};
    names.insert(names.end(), cols.begin(), cols.end());
    return names;
  };
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    if (need_path) files.Add(DataFile(r, "path"), names_of(kPathColumns));
    for (Figure f : figs) {
      const auto cols = SeriesColumns(f);
      if (!cols.empty()) files.Add(DataFile(r, ToString(f)), names_of(cols));
    }
    if (figs.contains(Figure::kActuators) && !actuators.columns[k].empty()) {
      files.Add(DataFile(r, "actuators"), names_of(actuators.columns[k]));
    }
    if (figs.contains(Figure::kCurrent) && !current.columns[k].empty()) {
      files.Add(DataFile(r, "current"), current.data[k].names());
    }
  }

  MakeDirs(dir);
  std::vector<fs::path> images;
  GnuplotQueue queue(options);
  const std::string window = WindowLines(options, runs);
  std::map<Figure, std::size_t> grid_columns;  // of the time-series figures
  for (Figure f : figs) {
    const std::string base(ToString(f));
    switch (f) {
      case Figure::kPath3d:
      case Figure::kPathXy:
      case Figure::kPathXz: {
        const auto refs = DistinctReferences(runs, kRefPosition);
        Render(options, dir, base, "path of each run and the reference", PathBody(options, f, runs, refs, files), &queue,
               &images);
        break;
      }
      case Figure::kPositionErrors: {
        const std::vector<SeriesSpec> specs = {{"err.x", "e_x = x_{ref} - x (m)", false, "", "", ""},
                                               {"err.y", "e_y = y_{ref} - y (m)", false, "", "", ""},
                                               {"err.z", "e_z = z_{ref} - z (m)", false, "", "", ""},
                                               {"err.pos", "|e_p| (m)", false, "", "", ""}};
        grid_columns[f] = GridColumns(specs.size());
        Render(options, dir, base, "position tracking errors (reference - actual, NED)",
               SeriesBody(base, files, FigureTitle(options, "position errors"), specs, runs, {}, window), &queue, &images);
        break;
      }
      case Figure::kAttitudeErrors: {
        const std::vector<SeriesSpec> specs = {{"err.phi", "e_φ (°)", true, "", "", ""},
                                               {"err.theta", "e_θ (°)", true, "", "", ""},
                                               {"err.psi", "e_ψ (°)", true, "", "", ""}};
        grid_columns[f] = GridColumns(specs.size());
        Render(options, dir, base, "attitude errors (reference - actual Euler zyx angles, wrapped)",
               SeriesBody(base, files, FigureTitle(options, "attitude errors"), specs, runs, {}, window), &queue, &images);
        break;
      }
      case Figure::kControlInputs: {
        std::vector<SeriesSpec> specs;
        for (int i = 0; i < 6; ++i) {
          const std::string tau = "tau." + std::string(kTauNames[i]);
          const std::string cmd = "tau_cmd." + std::string(kTauNames[i]);
          if (!AnyNonZero(runs, tau) && !AnyNonZero(runs, cmd)) continue;
          const std::string unit = i < 3 ? " (N)" : " (N m)";
          specs.push_back({tau, "τ_" + std::string(kTauNames[i]) + unit, false, "", cmd,
                           InputPanelSetup(options, runs, i)});
        }
        if (specs.empty()) {  // nothing was ever commanded: show the commanded zeros of all DOFs
          for (int i = 0; i < 6; ++i) {
            specs.push_back({"tau." + std::string(kTauNames[i]),
                             "τ_" + std::string(kTauNames[i]) + (i < 3 ? " (N)" : " (N m)"), false, "",
                             "tau_cmd." + std::string(kTauNames[i]), ""});
          }
        }
        grid_columns[f] = GridColumns(specs.size());
        Render(options, dir, base,
               "generalized forces: applied (solid) and commanded (dashed); y range from the applied force and the "
               "actuation limits (red dotted), commanded values beyond it are cut off",
               SeriesBody(base, files, FigureTitle(options, "control inputs (solid: applied, dashed: commanded)"), specs,
                          runs, {}, window),
               &queue, &images);
        break;
      }
      case Figure::kVelocities: {
        const auto refs = DistinctReferences(runs, Prefixed("ref.", kNuNames));
        std::vector<SeriesSpec> specs;
        // Row-major 3 x 2 grid: linear velocities left, angular rates right.
        for (int i : {0, 3, 1, 4, 2, 5}) {
          const std::string c(kNuNames[i]);
          specs.push_back({c, c + (i < 3 ? " (m/s)" : " (°/s)"), i >= 3, "ref." + c, "", ""});
        }
        grid_columns[f] = GridColumns(specs.size());
        Render(options, dir, base, "body velocities and their references",
               SeriesBody(base, files, FigureTitle(options, "body velocities"), specs, runs, refs, window), &queue, &images);
        break;
      }
      case Figure::kActuators:
        grid_columns[f] = GridColumns(actuators.panels.size());
        Render(options, dir, base,
               "actuator channels act.*: applied (solid) and held command act.*.cmd (dashed, where logged); y range "
               "from the values and the channel limits (red dotted)",
               ActuatorsBody(options, runs, actuators, files, window), &queue, &images);
        break;
      case Figure::kCurrent: {
        std::size_t panels = 0;
        const std::string body = CurrentBody(options, runs, current, files, window, &panels);
        grid_columns[f] = GridColumns(panels);
        Render(options, dir, base,
               "water current v_c in NED, its speed and the horizontal direction it flows towards (degrees from "
               "north, clockwise)",
               body, &queue, &images);
        break;
      }
    }
  }

  // The data: paths at most max_points rows per run (strided), time series thinned to two rows
  // per pixel column of their panels (SeriesPoints). One file per figure and run, so that each
  // script stays valid when another selection of figures is written into the same directory later.
  const auto write = [&](const Run& r, const std::string& suffix, const sim::Log& data) {
    files.Add(DataFile(r, suffix), data.names());  // the columns the script was written for
    WriteLogDataFile(dir / "plotdata" / (r.base + "_" + suffix + ".dat"), data);
  };
  const auto points = [&](Figure f) { return SeriesPoints(options, grid_columns.at(f)); };
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    if (need_path) {
      const std::vector<std::string> names = names_of(kPathColumns);
      std::vector<const std::vector<double>*> cols;
      for (const auto& c : names) cols.push_back(&Column(r, c));
      const auto rows = StrideRows(r.log->rows(), options.max_points);
      WriteDataFile(dir / "plotdata" / (r.base + "_path.dat"), names, cols, &rows);
    }
    for (Figure f : figs) {
      const auto cols = SeriesColumns(f);
      if (!cols.empty()) write(r, std::string(ToString(f)), ThinEnvelope(*r.log, cols, points(f)));
    }
    if (figs.contains(Figure::kActuators) && !actuators.columns[k].empty()) {
      write(r, "actuators", ThinEnvelope(*r.log, actuators.columns[k], points(Figure::kActuators)));
    }
    if (figs.contains(Figure::kCurrent) && !current.columns[k].empty()) {
      const sim::Log& c = current.data[k];
      const std::vector<std::string> cols(c.names().begin() + 1, c.names().end());
      write(r, "current", ThinEnvelope(c, cols, points(Figure::kCurrent)));
    }
  }
  queue.Run();
  return images;
}

std::vector<fs::path> WriteTelemetryPlot(const std::vector<PlotSeries>& series, const fs::path& dir,
                                         const TelemetryPlot& plot, const PlotOptions& options) {
  CheckOptions(options);
  const std::vector<Run> runs = CheckRuns(series);
  if (plot.name.empty()) throw Error("telemetry plot needs a name");
  for (char c : plot.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) {
      throw Error("telemetry plot name '" + plot.name + "' may contain only letters, digits, '_' and '-'");
    }
  }
  if (plot.columns.empty()) throw Error("telemetry plot '" + plot.name + "' has no columns");
  for (const auto& c : plot.columns) {
    if (c == "t") throw Error("telemetry plot '" + plot.name + "': 't' is the abscissa, not a plotted column");
    if (std::count(plot.columns.begin(), plot.columns.end(), c) > 1) {
      throw Error("telemetry plot '" + plot.name + "' lists column '" + c + "' twice");
    }
    CheckPlotColumnName(c);
  }
  for (const auto& l : plot.reference_lines) {
    if (!std::isfinite(l.value)) throw Error("reference line '" + l.label + "' has a non-finite value");
    if (!l.column.empty() && std::find(plot.columns.begin(), plot.columns.end(), l.column) == plot.columns.end()) {
      throw Error("reference line '" + l.label + "' belongs to column '" + l.column + "', which is not plotted");
    }
  }
  for (const auto& r : runs) {
    Column(r, "t");
    for (const auto& c : plot.columns) Column(r, c);
  }

  MakeDirs(dir);
  const std::string suffix = plot.name;
  DataColumns files;
  const std::size_t points = SeriesPoints(options, plot.panels ? GridColumns(plot.columns.size()) : 1);
  for (const auto& r : runs) {
    const sim::Log data = ThinEnvelope(*r.log, plot.columns, points);
    WriteLogDataFile(dir / "plotdata" / (r.base + "_" + suffix + ".dat"), data);
    files.Add(DataFile(r, suffix), data.names());
  }

  auto ref_curves = [&](const std::string& column, std::vector<Curve>* curves) {
    int j = 0;
    for (const auto& l : plot.reference_lines) {
      if (!l.column.empty() && l.column != column && !column.empty()) continue;
      curves->push_back({"with lines lc rgb '#404040' lw 1.5 dt " + std::to_string(2 + j % 4) + " " + Title(l.label),
                         ScriptNumber(l.value)});
      ++j;
    }
  };
  const std::string title = FigureTitle(options, plot.title.empty() ? plot.name : plot.title);
  std::string body;
  if (plot.panels) {
    std::vector<Panel> panels;
    for (const auto& c : plot.columns) {
      Panel p;
      p.y_label = c;
      p.enhanced_label = false;
      for (std::size_t k = 0; k < runs.size(); ++k) {
        const std::string file = DataFile(runs[k], suffix);
        p.curves.push_back({files.Using(file, {"t", c}) + " with lines lt " + std::to_string(Style(k)) + " " +
                                PanelTitle(panels.empty(), runs[k].label),
                            file});
      }
      ref_curves(c, &p.curves);
      panels.push_back(std::move(p));
    }
    body = PanelGrid(title, panels);
  } else {
    std::vector<Curve> curves;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      for (std::size_t c = 0; c < plot.columns.size(); ++c) {
        const std::string name = runs.size() == 1 ? plot.columns[c] : runs[k].label + ": " + plot.columns[c];
        const std::string file = DataFile(runs[k], suffix);
        curves.push_back({files.Using(file, {"t", plot.columns[c]}) + " with lines lt " +
                              std::to_string(Style(k * plot.columns.size() + c)) + " " + Title(name),
                          file});
      }
    }
    ref_curves("", &curves);
    body = "  reset\n  set datafile columnheaders\n  set grid\n  set key top right opaque box samplen 3 font ',9'\n  set offsets 0, 0, graph 0.05, graph 0.05\n";
    body += "  set title " + Gp(title) + " noenhanced\n";
    body += "  set xlabel " + Gp(plot.x_label) + " noenhanced\n  set ylabel " + Gp(plot.y_label) + " noenhanced\n";
    body += PlotCommand("plot", curves);
  }
  std::vector<fs::path> images;
  GnuplotQueue queue(options);
  Render(options, dir, plot.name, "telemetry " + plot.name, body, &queue, &images);
  queue.Run();
  return images;
}

}  // namespace uvtrack::output
