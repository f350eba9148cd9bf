#include "uvtrack/output/html_report.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

#include "uvtrack/common/error.hpp"
#include "uvtrack/output/staging.hpp"

namespace uvtrack::output {

namespace fs = std::filesystem;

namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool StartsWith(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

std::string Lower(std::string_view s) {
  std::string o(s);
  for (char& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return o;
}

/// A relative path or an http(s) URL; anything with another scheme, or "//host", is refused.
bool SafeLink(std::string_view url) {
  if (url.empty()) return false;
  const std::string l = Lower(url);
  if (StartsWith(l, "http://") || StartsWith(l, "https://")) return true;
  if (StartsWith(url, "//")) return false;
  for (char c : url) {
    if (c == ':') return false;  // a scheme (a colon before any / ? #)
    if (c == '/' || c == '?' || c == '#') break;
    if (static_cast<unsigned char>(c) < 0x20) return false;
  }
  return true;
}

/// A relative file path as a URL path: every byte but unreserved ones and '/' percent-encoded.
std::string EncodePath(const std::string& p) {
  static const char* hex = "0123456789ABCDEF";
  std::string o;
  for (char ch : p) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      o += ch;
    } else {
      o += '%';
      o += hex[c >> 4];
      o += hex[c & 15];
    }
  }
  return o;
}

/// Inline Markdown: `code`, **bold**, [text](link), ![alt](image) (as a link); the rest escaped.
std::string Inline(std::string_view s) {
  std::string o;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '`') {
      const std::size_t end = s.find('`', i + 1);
      if (end != std::string_view::npos && end > i + 1) {
        o += "<code>" + EscapeHtml(s.substr(i + 1, end - i - 1)) + "</code>";
        i = end + 1;
        continue;
      }
    } else if (c == '*' && s.substr(i, 2) == "**") {
      const std::size_t end = s.find("**", i + 2);
      if (end != std::string_view::npos && end > i + 2) {
        o += "<strong>" + Inline(s.substr(i + 2, end - i - 2)) + "</strong>";
        i = end + 2;
        continue;
      }
    } else if (c == '[' || (c == '!' && i + 1 < s.size() && s[i + 1] == '[')) {
      const std::size_t open = c == '!' ? i + 1 : i;
      const std::size_t mid = s.find("](", open);
      const std::size_t close = mid == std::string_view::npos ? mid : s.find(')', mid + 2);
      if (close != std::string_view::npos) {
        const std::string_view text = s.substr(open + 1, mid - open - 1);
        const std::string_view url = s.substr(mid + 2, close - mid - 2);
        if (text.find('[') == std::string_view::npos && url.find(' ') == std::string_view::npos && SafeLink(url)) {
          o += "<a href=\"" + EscapeHtml(url) + "\">" + Inline(text) + "</a>";
          i = close + 1;
          continue;
        }
      }
    }
    o += EscapeHtml(s.substr(i, 1));
    ++i;
  }
  return o;
}

bool IsRule(std::string_view line) {
  line = Trim(line);
  if (line.empty() || line.front() != '|') return false;
  bool dash = false;
  for (char c : line) {
    if (c == '-') {
      dash = true;
    } else if (c != '|' && c != ':' && c != ' ') {
      return false;
    }
  }
  return dash;
}

/// The cells of a pipe-table line (outer pipes removed, `\|` unescaped, cells trimmed).
std::vector<std::string> Cells(std::string_view line) {
  line = Trim(line);
  if (!line.empty() && line.front() == '|') line.remove_prefix(1);
  if (!line.empty() && line.back() == '|' && !(line.size() >= 2 && line[line.size() - 2] == '\\')) line.remove_suffix(1);
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cur += '|';
      ++i;
    } else if (line[i] == '|') {
      cells.emplace_back(Trim(cur));
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  cells.emplace_back(Trim(cur));
  return cells;
}

bool IsHeading(std::string_view line, int* level, std::string_view* text) {
  std::size_t n = 0;
  while (n < line.size() && line[n] == '#') ++n;
  if (n == 0 || n > 6 || n >= line.size() || line[n] != ' ') return false;
  *level = static_cast<int>(n);
  *text = Trim(line.substr(n + 1));
  return true;
}

bool IsBullet(std::string_view line) { return StartsWith(line, "- ") || StartsWith(line, "* "); }

/// A line that is exactly ![alt](url).
bool IsImageLine(std::string_view line, std::string_view* alt, std::string_view* url) {
  line = Trim(line);
  if (!StartsWith(line, "![") || line.back() != ')') return false;
  const std::size_t mid = line.find("](");
  if (mid == std::string_view::npos) return false;
  *alt = line.substr(2, mid - 2);
  *url = line.substr(mid + 2, line.size() - mid - 3);
  return url->find(')') == std::string_view::npos && url->find(' ') == std::string_view::npos &&
         alt->find(']') == std::string_view::npos;
}

bool IsFence(std::string_view line) { return StartsWith(Trim(line), "```"); }

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error("cannot read " + p.string());
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// The <figure> of an SVG file (path relative to base), or a note saying why it is not inlined;
/// `count` counts the figures inlined (the figure's number).
std::string FigureHtml(const fs::path& base, const std::string& rel, const std::string& caption, int* count) {
  const std::string link = "<a href=\"" + EscapeHtml(EncodePath(rel)) + "\">" + EscapeHtml(rel) + "</a>";
  const int number = *count + 1;
  std::string svg;
  try {
    svg = InlineSvg(ReadFile(base / rel), "f" + std::to_string(number) + "-");
    *count = number;
  } catch (const Error& e) {
    return "<p class=\"missing\">Figure " + EscapeHtml(caption) + " (" + link + ") is not inlined: " + EscapeHtml(e.what()) +
           "</p>\n";
  }
  std::string png = rel.substr(0, rel.size() - 4) + ".png";
  std::error_code ec;
  std::string also;
  if (fs::is_regular_file(base / png, ec)) {
    also = ", <a href=\"" + EscapeHtml(EncodePath(png)) + "\">" + EscapeHtml(fs::path(png).filename().string()) + "</a>";
  }
  return "<figure class=\"plot\" id=\"figure-" + std::to_string(number) + "\">\n" + svg + "\n<figcaption>" +
         EscapeHtml(caption) + " — " + link + also + "</figcaption>\n</figure>\n";
}

class Renderer {
 public:
  Renderer(const HtmlRenderOptions& o, std::vector<std::string>* inlined, int* figure_count)
      : o_(o), inlined_(inlined), figures_(figure_count) {}

  std::string Render(std::string_view md) {
    std::vector<std::string_view> lines;
    std::size_t start = 0;
    while (start <= md.size()) {
      std::size_t end = md.find('\n', start);
      if (end == std::string_view::npos) end = md.size();
      std::string_view l = md.substr(start, end - start);
      if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
      lines.push_back(l);
      start = end + 1;
    }
    if (!lines.empty() && lines.back().empty()) lines.pop_back();
    std::string out;
    std::size_t i = 0;
    while (i < lines.size()) {
      const std::string_view line = lines[i];
      int level = 0;
      std::string_view text, alt, url;
      if (Trim(line).empty()) {
        ++i;
      } else if (IsFence(line)) {
        std::string code;
        ++i;
        while (i < lines.size() && !IsFence(lines[i])) code += EscapeHtml(lines[i++]) + "\n";
        if (i < lines.size()) ++i;
        out += "<pre><code>" + code + "</code></pre>\n";
      } else if (IsHeading(line, &level, &text)) {
        const std::string h = "h" + std::to_string(level);
        out += "<" + h + " id=\"" + Slug(text) + "\">" + Inline(text) + "</" + h + ">\n";
        ++i;
      } else if (Trim(line).front() == '|' && i + 1 < lines.size() && IsRule(lines[i + 1])) {
        std::vector<std::string_view> rows;
        rows.push_back(line);
        i += 2;
        while (i < lines.size() && !Trim(lines[i]).empty() && Trim(lines[i]).front() == '|') rows.push_back(lines[i++]);
        out += Table(rows);
      } else if (IsBullet(line)) {
        out += "<ul>\n";
        while (i < lines.size() && IsBullet(lines[i])) {
          std::string item(Trim(lines[i].substr(2)));
          ++i;
          while (i < lines.size() && !Trim(lines[i]).empty() && (lines[i].front() == ' ' || lines[i].front() == '\t') &&
                 !IsBullet(Trim(lines[i]))) {
            item += "\n" + std::string(Trim(lines[i++]));
          }
          out += "<li>" + Inline(item) + "</li>\n";
          // A nested bullet ("  - x") is kept as an item of this list.
          while (i < lines.size() && !Trim(lines[i]).empty() && lines[i].front() == ' ' && IsBullet(Trim(lines[i]))) {
            out += "<li class=\"nested\">" + Inline(Trim(Trim(lines[i++]).substr(2))) + "</li>\n";
          }
        }
        out += "</ul>\n";
      } else if (IsImageLine(line, &alt, &url)) {
        out += Image(alt, url);
        ++i;
      } else {
        std::string para;
        while (i < lines.size() && !Trim(lines[i]).empty()) {
          const std::string_view l = lines[i];
          if (!para.empty() && (IsFence(l) || IsHeading(l, &level, &text) || IsBullet(l) || IsImageLine(l, &alt, &url) ||
                                (Trim(l).front() == '|' && i + 1 < lines.size() && IsRule(lines[i + 1])))) {
            break;
          }
          para += (para.empty() ? "" : "\n") + std::string(Trim(l));
          ++i;
        }
        out += "<p>" + Inline(para) + "</p>\n";
      }
    }
    return out;
  }

 private:
  std::string Slug(std::string_view text) {
    std::string s;
    for (char ch : text) {
      const auto c = static_cast<unsigned char>(ch);
      if (std::isalnum(c)) {
        s += static_cast<char>(std::tolower(c));
      } else if (!s.empty() && s.back() != '-') {
        s += '-';
      }
    }
    while (!s.empty() && s.back() == '-') s.pop_back();
    if (s.empty()) s = "section";
    const int n = ++slugs_[s];
    return n == 1 ? s : s + "-" + std::to_string(n);
  }

  std::string Table(const std::vector<std::string_view>& rows) {
    const std::vector<std::string> header = Cells(rows.front());
    std::string body;
    bool verdicts = false;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::vector<std::string> cells = Cells(rows[r]);
      body += "<tr>";
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const HtmlCell cell{c < header.size() ? std::string_view(header[c]) : std::string_view(), cells.front(), cells[c]};
        const std::string cls = o_.cell_class ? o_.cell_class(cell) : DefaultCellClass(cell);
        verdicts = verdicts || !cls.empty();
        body += cls.empty() ? "<td>" : "<td class=\"" + EscapeHtml(cls) + "\">";
        body += Inline(cells[c]) + "</td>";
      }
      body += "</tr>\n";
    }
    std::string out = verdicts ? "<table class=\"verdicts\">\n<thead><tr>" : "<table>\n<thead><tr>";
    for (const auto& h : header) out += "<th>" + Inline(h) + "</th>";
    return out + "</tr></thead>\n<tbody>\n" + body + "</tbody>\n</table>\n";
  }

  std::string Image(std::string_view alt, std::string_view url) {
    const std::string u(url);
    const fs::path p = fs::path(u).lexically_normal();
    const bool local = SafeLink(url) && !StartsWith(Lower(url), "http") && p.is_relative() && !p.empty() &&
                       !StartsWith(p.generic_string(), "..");
    if (local && !o_.base_dir.empty()) {
      fs::path svg = p;
      svg.replace_extension(".svg");
      std::error_code ec;
      if (fs::is_regular_file(o_.base_dir / svg, ec)) {
        if (inlined_) inlined_->push_back(svg.generic_string());
        return FigureHtml(o_.base_dir, svg.generic_string(), std::string(alt), figures_);
      }
    }
    if (!SafeLink(url)) return "<p>" + EscapeHtml(std::string("![") + std::string(alt) + "](" + u + ")") + "</p>\n";
    return "<p class=\"missing\">Figure <a href=\"" + EscapeHtml(url) + "\">" + EscapeHtml(alt) +
           "</a> (no SVG beside it to inline)</p>\n";
  }

  const HtmlRenderOptions& o_;
  std::vector<std::string>* inlined_;
  int* figures_;
  std::map<std::string, int> slugs_;
};

constexpr const char* kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;line-height:1.45;color:#1b1f24;background:#fff;margin:0}
main{max-width:1240px;margin:0 auto;padding:1.5rem 2rem 3rem}
h1{font-size:1.7rem;border-bottom:2px solid #d0d7de;padding-bottom:.3rem}
h2{font-size:1.35rem;border-bottom:1px solid #d0d7de;padding-bottom:.2rem;margin-top:2rem}
h3{font-size:1.12rem;margin-top:1.5rem}
code{font-family:ui-monospace,"DejaVu Sans Mono",monospace;font-size:.9em;background:#f3f4f6;padding:.05em .3em;border-radius:3px}
pre{background:#f3f4f6;padding:.7rem;overflow-x:auto}
pre code{background:none;padding:0}
table{border-collapse:collapse;margin:.8rem 0;font-size:.9rem;display:block;overflow-x:auto;max-width:100%}
th,td{border:1px solid #d0d7de;padding:.25rem .55rem;text-align:left;vertical-align:top}
th{background:#f6f8fa}
tbody tr:nth-child(even) td:not(.pass):not(.fail){background:#fbfcfd}
td.pass{background:#dafbe1;color:#116329;font-weight:600}
td.fail{background:#ffebe9;color:#a40e26;font-weight:600}
figure.plot{margin:1.2rem 0;border:1px solid #d0d7de;padding:.5rem;background:#fff}
figure.plot svg{display:block;width:100%;height:auto;max-width:1200px}
figcaption{font-size:.85rem;color:#57606a;margin-top:.3rem}
p.missing,p.note{color:#57606a;font-style:italic}
li.nested{margin-left:1.5rem}
footer{margin-top:3rem;font-size:.8rem;color:#57606a;border-top:1px solid #d0d7de;padding-top:.5rem}
)";

/// SVG files under `dir` (recursively), relative to `base`, sorted.
std::vector<std::string> SvgFiles(const fs::path& base, const std::string& dir) {
  std::vector<std::string> v;
  std::error_code ec;
  if (!fs::is_directory(base / dir, ec)) return v;
  for (auto it = fs::recursive_directory_iterator(base / dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_regular_file(ec) && it->path().extension() == ".svg") {
      v.push_back(it->path().lexically_relative(base).generic_string());
    }
  }
  std::sort(v.begin(), v.end());
  return v;
}

/// Visible entries of a folder, sorted, folders with a trailing '/'.
std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> v;
  std::error_code ec;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name.front() == '.' || name == "report.html" ||
        (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0)) {
      continue;
    }
    v.push_back(name + (it->is_directory(ec) ? "/" : ""));
  }
  std::sort(v.begin(), v.end());
  return v;
}

std::string FileLink(const std::string& rel) {
  return "<a href=\"" + EscapeHtml(EncodePath(rel)) + "\">" + EscapeHtml(rel) + "</a>";
}

}  // namespace

std::string EscapeHtml(std::string_view text) {
  std::string o;
  o.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string DefaultCellClass(const HtmlCell& cell) {
  const std::size_t sp = cell.text.find_last_of(' ');
  const std::string_view last = sp == std::string_view::npos ? cell.text : cell.text.substr(sp + 1);
  if (last == "pass") return "pass";
  if (last == "FAIL" || last == "**FAIL**") return "fail";
  return "";
}

std::string MarkdownToHtml(std::string_view markdown, const HtmlRenderOptions& options, std::vector<std::string>* inlined) {
  int figures = 0;
  return Renderer(options, inlined, &figures).Render(markdown);
}

std::string InlineSvg(std::string_view svg, const std::string& id_prefix) {
  const std::size_t root = svg.find("<svg");
  if (root == std::string_view::npos) throw Error("no <svg> element");
  std::string_view s = svg.substr(root);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (s.size() < 6 || s.substr(s.size() - 6) != "</svg>") throw Error("SVG truncated: no closing </svg>");
  const std::string low = Lower(s);
  if (low.find("<svg", 4) != std::string::npos) throw Error("nested <svg> element");
  for (const char* bad : {"<script", "<foreignobject", "<iframe", "<image", "@import", "url(http", "url('http", "url(\"http",
                          "href=\"http", "href='http", "href=\"//", "href='//", "javascript:", "<!entity"}) {
    if (low.find(bad) != std::string::npos) throw Error(std::string("refused: the SVG contains ") + bad);
  }
  // Event attributes (onload=, onclick=, ...).
  for (std::size_t k = low.find("on"); k != std::string::npos; k = low.find("on", k + 2)) {
    if (k == 0 || !std::isspace(static_cast<unsigned char>(low[k - 1]))) continue;
    std::size_t e = k + 2;
    while (e < low.size() && std::isalpha(static_cast<unsigned char>(low[e]))) ++e;
    while (e < low.size() && std::isspace(static_cast<unsigned char>(low[e]))) ++e;
    if (e > k + 2 && e + 1 < low.size() && low[e] == '=' && (low[e + 1] == '"' || low[e + 1] == '\'')) throw Error("refused: the SVG has an event attribute");
  }
  // Prefix ids and the references to them: id="x", href="#x" (xlink:href too), url(#x).
  std::string o;
  o.reserve(s.size() + 64);
  std::size_t i = 0;
  while (i < s.size()) {
    bool done = false;
    for (const std::string_view pat : {std::string_view("id="), std::string_view("href=")}) {
      if (s.substr(i, pat.size()) != pat || (i > 0 && !(std::isspace(static_cast<unsigned char>(s[i - 1])) || s[i - 1] == ':'))) {
        continue;
      }
      const std::size_t q = i + pat.size();
      if (q >= s.size() || (s[q] != '"' && s[q] != '\'')) continue;
      o.append(s.substr(i, pat.size() + 1));
      i = q + 1;
      if (pat == "id=") {
        o += id_prefix;
      } else if (i < s.size() && s[i] == '#') {
        o += '#' + id_prefix;
        ++i;
      }
      done = true;
      break;
    }
    if (done) continue;
    if (s.substr(i, 5) == "url(#") {
      o += "url(#" + id_prefix;
      i += 5;
      continue;
    }
    o += s[i++];
  }
  return o;
}

std::string RenderHtmlReport(std::string_view markdown, const HtmlReportOptions& options) {
  std::vector<std::string> inlined;
  int figures = 0;
  Renderer renderer(options.render, &inlined, &figures);
  const std::string body = renderer.Render(markdown);
  const fs::path& base = options.render.base_dir;

  std::string fig;
  // Without plots a folder may still hold the figures of an earlier run (campaign-report --no-plots):
  // they are not this command's, so not shown.
  for (const auto& dir : options.plots ? options.figure_dirs : std::vector<std::string>{}) {
    for (const auto& rel : SvgFiles(base, dir)) {
      if (std::find(inlined.begin(), inlined.end(), rel) != inlined.end()) continue;
      inlined.push_back(rel);
      fig += FigureHtml(base, rel, fs::path(rel).stem().string(), &figures);
    }
  }
  std::string figures_section = "<section id=\"figures\">\n<h2>Figures</h2>\n";
  if (!options.plots) {
    figures_section += "<p class=\"note\">Figures are off (--no-plots): this page has no figures.</p>\n";
  } else if (figures == 0) {
    figures_section += "<p class=\"note\">No figures: this report draws none, or gnuplot was not available (see "
                       "the command's warnings; <code>make deps</code> installs it).</p>\n";
  } else if (fig.empty()) {
    figures_section += "<p class=\"note\">All " + std::to_string(figures) + " figures are shown above, beside their "
                       "results.</p>\n";
  } else {
    figures_section += fig;
  }
  figures_section += "</section>\n";

  std::string files = "<section id=\"files\">\n<h2>Files</h2>\n<p>Everything this command wrote, beside this "
                      "page (relative links).</p>\n<ul>\n";
  if (!base.empty()) {
    for (const auto& e : Entries(base)) {
      files += "<li>" + FileLink(e);
      const std::string name = e.back() == '/' ? e.substr(0, e.size() - 1) : e;
      if (e.back() == '/' &&
          std::find(options.list_subfolders.begin(), options.list_subfolders.end(), name) != options.list_subfolders.end()) {
        files += "\n<ul>\n";
        for (const auto& sub : Entries(base / name)) files += "<li>" + FileLink(name + "/" + sub) + "</li>\n";
        files += "</ul>\n";
      }
      files += "</li>\n";
    }
  }
  files += "</ul>\n</section>\n";

  std::string page = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                     "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src "
                     "'unsafe-inline'\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                     "<title>" + EscapeHtml(options.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<main>\n";
  page += body + figures_section + files;
  page += "<footer>Written by uvtrack";
  if (!options.source_name.empty()) page += " from " + FileLink(options.source_name);
  page += "; self-contained: the figures are inlined SVG, the page loads nothing.</footer>\n</main>\n</body>\n</html>\n";
  return page;
}

void WriteHtmlReport(const fs::path& path, std::string_view markdown, const HtmlReportOptions& options) {
  WriteTextFile(path, RenderHtmlReport(markdown, options));
}

}  // namespace uvtrack::output
