// report.html: a self-contained page beside a command's Markdown report (docs/reports.md).
//
// The page is rendered from the same Markdown text the command writes (report.md, metrics.md,
// summary.md), by a small strict renderer of the subset our reports use:
//   # .. ###### headings, paragraphs, pipe tables (a header row, a |---| rule, `\|` for a pipe in a
//   cell), "- " / "* " bullet lists (an indented line continues the item), fenced ``` code blocks,
//   and inline `code`, **bold**, [text](link) and ![alt](image) (an image alone on its line).
// Everything is HTML-escaped (& < > " '); a line the renderer does not understand is kept as
// escaped text of a paragraph, never dropped. Links: relative paths and http(s) URLs (plain
// anchors, never fetched); any other scheme (javascript:, data:, file:, //host) is shown as text.
//
// Figures are inlined, never linked: an image line ![alt](figures/x.png) whose sibling x.svg exists
// under the page's folder is replaced by that SVG's text; every other SVG under the figure folders
// goes into a "Figures" section at the end. An SVG is inlined only when it is a plain drawing (one
// <svg> root; no script, foreignObject, event attribute or external reference); its ids are
// prefixed so that several figures can share the page. Without figures the page says why.
//
// Table cells get a class: "pass" for a cell whose last word is `pass`, "fail" for `FAIL` or
// `**FAIL**` (the checks tables of src/study), or whatever HtmlReportOptions::cell_class says.
// The page loads nothing: inline CSS, no script, a Content-Security-Policy that forbids fetching.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace uvtrack::output {

/// &, <, >, " and ' as entities.
std::string EscapeHtml(std::string_view text);

/// A table cell, for HtmlReportOptions::cell_class.
struct HtmlCell {
  std::string_view column;  ///< the column's header text (Markdown source, trimmed)
  std::string_view row;     ///< the row's first cell (Markdown source, trimmed)
  std::string_view text;    ///< the cell (Markdown source, trimmed)
};

/// "pass", "fail" or "" for the checks tables' verdict cells (last word pass, FAIL or **FAIL**).
std::string DefaultCellClass(const HtmlCell& cell);

struct HtmlRenderOptions {
  /// The folder the page is written to: image lines are inlined from SVG files under it. Empty:
  /// image lines become links.
  std::filesystem::path base_dir;
  /// Class of a table cell ("pass", "fail" or empty); DefaultCellClass when not set.
  std::function<std::string(const HtmlCell&)> cell_class;
};

/// The HTML of a Markdown text (a fragment, no <html>). `inlined` (optional) receives the paths,
/// relative to base_dir, of the SVG files inlined.
std::string MarkdownToHtml(std::string_view markdown, const HtmlRenderOptions& options,
                           std::vector<std::string>* inlined = nullptr);

/// An SVG file's text made fit for inlining: the XML prolog and doctype removed, every id (and
/// every #reference to it) prefixed with `id_prefix`. Throws uvtrack::Error (saying why) when the
/// text is not a plain drawing.
std::string InlineSvg(std::string_view svg, const std::string& id_prefix);

struct HtmlReportOptions {
  std::string title;  ///< <title> of the page
  HtmlRenderOptions render;
  /// Folders (relative to render.base_dir) searched, recursively, for SVG figures not already
  /// inlined by an image line; they are inlined in a "Figures" section in path order.
  std::vector<std::string> figure_dirs;
  /// False: the command ran with --no-plots; the page says that it has no figures.
  bool plots = true;
  /// Folders (relative to render.base_dir) whose entries the "Files" section lists as well, one
  /// level deep (e.g. "runs"); the folder's top-level entries are always listed.
  std::vector<std::string> list_subfolders;
  /// The Markdown file the page is rendered from (named in the page's footer), e.g. "report.md".
  std::string source_name;
};

/// The whole page: the rendered Markdown, the Figures section, the Files section (relative links
/// to what is in render.base_dir, report.html itself and hidden files excepted).
std::string RenderHtmlReport(std::string_view markdown, const HtmlReportOptions& options);

/// RenderHtmlReport written to `path` through WriteTextFile (throws uvtrack::WriteError on failure).
void WriteHtmlReport(const std::filesystem::path& path, std::string_view markdown, const HtmlReportOptions& options);

}  // namespace uvtrack::output
