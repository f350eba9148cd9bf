// The report.html renderer (output/html_report.hpp, docs/reports.md): the Markdown subset, HTML
// escaping in every context, the verdict classes, SVG inlining and the page around it.
#include "uvtrack/output/html_report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "uvtrack/common/error.hpp"

namespace uvtrack::output {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::size_t Count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t k = s.find(part); k != std::string::npos; k = s.find(part, k + part.size())) ++n;
  return n;
}

std::string Html(const std::string& md) { return MarkdownToHtml(md, {}); }

/// No raw markup character of the input survives outside the renderer's own tags: every <, >, ",
/// & of `html` belongs to a tag or entity the renderer wrote.
void ExpectNoRawInjection(const std::string& html) {
  EXPECT_FALSE(Contains(html, "<script")) << html;
  EXPECT_FALSE(Contains(html, "<b>")) << html;
  EXPECT_FALSE(Contains(html, "\"x\"")) << html;
  EXPECT_FALSE(Contains(html, "& ")) << html;
}

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("uvtrack_html_test_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

const char* kSvg =
    "<?xml version=\"1.0\" encoding=\"utf-8\"  standalone=\"no\"?>\n"
    "<!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\" \"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\">\n"
    "<svg viewBox=\"0 0 10 10\" xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\">\n"
    "<defs><path id='gpPt0' d='M0,0'/><clipPath id=\"c1\"><rect/></clipPath></defs>\n"
    "<use xlink:href='#gpPt0'/><g clip-path=\"url(#c1)\"><text>a&lt;b</text></g>\n"
    "</svg>\n";

TEST(HtmlEscape, EveryMarkupCharacter) {
  EXPECT_EQ(EscapeHtml("<a href=\"x\">'&'</a>"), "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;");
  EXPECT_EQ(EscapeHtml("plain"), "plain");
}

TEST(HtmlMarkdown, EscapesInEveryContext) {
  const std::string evil = "<script>alert(\"x\")</script> & <b>";
  for (const std::string& md : std::vector<std::string>{
           "# " + evil + "\n",                                  // heading
           evil + "\n",                                         // paragraph
           "- " + evil + "\n",                                  // bullet
           "| h |\n|---|\n| " + evil + " |\n",                  // table cell
           "| " + evil + " |\n|---|\n| x |\n",                  // table header
           "`" + evil + "`\n",                                  // code span
           "**" + evil + "**\n",                                // bold
           "```\n" + evil + "\n```\n",                          // code block
           "[" + evil + "](runs/a)\n",                          // link text
           "![" + evil + "](figures/none.png)\n",               // image alt
       }) {
    const std::string html = Html(md);
    ExpectNoRawInjection(html);
    EXPECT_TRUE(Contains(html, "&lt;script&gt;")) << md << "\n" << html;
    EXPECT_TRUE(Contains(html, "&amp;")) << md << "\n" << html;
    EXPECT_TRUE(Contains(html, "&quot;x&quot;")) << md << "\n" << html;
  }
}

TEST(HtmlMarkdown, EscapesLinkTargets) {
  const std::string html = Html("[a](runs/x\"onmouseover=\"y)\n");
  EXPECT_TRUE(Contains(html, "href=\"runs/x&quot;onmouseover=&quot;y\"")) << html;
  // Schemes other than http(s) are not links: the text stays, escaped.
  for (const std::string url : {"javascript:alert(1)", "data:text/html,x", "file:///etc/passwd", "//evil.example/x"}) {
    const std::string h = Html("[a](" + url + ")\n");
    EXPECT_FALSE(Contains(h, "href")) << h;
    EXPECT_TRUE(Contains(h, "[a](")) << h;
  }
  EXPECT_TRUE(Contains(Html("[paper](https://doi.org/10.1/x)\n"), "<a href=\"https://doi.org/10.1/x\">paper</a>"));
}

TEST(HtmlMarkdown, HeadingsParagraphsListsInline) {
  const std::string html = Html(
      "# Reproduction study `x`\n\n**Paper:** A & B (2018)\nsecond line\n\n## Checks (1 of 2 pass)\n\n"
      "- **`c1`** — first\n  continued\n- second [runs](runs/)\n");
  EXPECT_TRUE(Contains(html, "<h1 id=\"reproduction-study-x\">Reproduction study <code>x</code></h1>")) << html;
  EXPECT_TRUE(Contains(html, "<p><strong>Paper:</strong> A &amp; B (2018)\nsecond line</p>")) << html;
  EXPECT_TRUE(Contains(html, "<h2 id=\"checks-1-of-2-pass\">")) << html;
  EXPECT_TRUE(Contains(html, "<li><strong><code>c1</code></strong> — first\ncontinued</li>")) << html;
  EXPECT_TRUE(Contains(html, "<li>second <a href=\"runs/\">runs</a></li>")) << html;
  EXPECT_EQ(Count(html, "<ul>"), 1u);
  // The same heading twice: distinct ids.
  const std::string twice = Html("## a\n\n## a\n");
  EXPECT_TRUE(Contains(twice, "id=\"a\"") && Contains(twice, "id=\"a-2\"")) << twice;
}

TEST(HtmlMarkdown, TablesWithVerdictClasses) {
  // As ChecksTable (src/study/study.cpp) and ReadingsMarkdown (study_common.cpp) write them.
  const std::string html = Html(
      "| check | paper | ours | criterion | result |\n|---|---|---|---|---|\n"
      "| `a` | 1 m | 1.1 m | <= 2 m | pass |\n"
      "| `b` | 1 m | 3 m | <= 2 m | **FAIL** |\n"
      "| `c\\|d` | x | y | z | 0.5 pass |\n"
      "| `e` | x | y | must pass or fail | 0.7 **FAIL** |\n");
  EXPECT_TRUE(Contains(html, "<table class=\"verdicts\">")) << html;
  EXPECT_TRUE(Contains(html, "<th>check</th><th>paper</th><th>ours</th><th>criterion</th><th>result</th>")) << html;
  EXPECT_TRUE(Contains(html, "<td class=\"pass\">pass</td>")) << html;
  EXPECT_TRUE(Contains(html, "<td class=\"fail\"><strong>FAIL</strong></td>")) << html;
  EXPECT_TRUE(Contains(html, "<td class=\"pass\">0.5 pass</td>")) << html;
  EXPECT_TRUE(Contains(html, "<td class=\"fail\">0.7 <strong>FAIL</strong></td>")) << html;
  EXPECT_TRUE(Contains(html, "<td>&lt;= 2 m</td>")) << html;
  EXPECT_TRUE(Contains(html, "<td><code>c|d</code></td>")) << html;
  EXPECT_TRUE(Contains(html, "<td>must pass or fail</td>")) << "only the last word decides: " << html;
  EXPECT_EQ(Count(html, "class=\"pass\""), 2u);
  EXPECT_EQ(Count(html, "class=\"fail\""), 2u);
  EXPECT_EQ(Count(html, "<tr>"), 5u);
  // AlignedMarkdown's rule and padding (campaign summaries).
  const std::string aligned = Html("| a   | b |\n|-----|---|\n| x   | y |\n");
  EXPECT_TRUE(Contains(aligned, "<th>a</th><th>b</th>")) << aligned;
  EXPECT_TRUE(Contains(aligned, "<td>x</td><td>y</td>")) << aligned;
  EXPECT_FALSE(Contains(aligned, "verdicts"));
}

TEST(HtmlMarkdown, CustomCellClass) {
  HtmlRenderOptions o;
  o.cell_class = [](const HtmlCell& c) {
    if (c.row != "status" || c.column == "metric" || c.column == "unit") return std::string();
    return std::string(c.text == "reached_end" ? "pass" : "fail");
  };
  const std::string html = MarkdownToHtml(
      "| metric | unit | pid | ct |\n|---|---|---|---|\n| status |  | reached_end | diverged |\n| pos | m | pass | 2 |\n", o);
  EXPECT_TRUE(Contains(html, "<td>status</td><td></td><td class=\"pass\">reached_end</td>"
                             "<td class=\"fail\">diverged</td>")) << html;
  EXPECT_TRUE(Contains(html, "<td>pos</td><td>m</td><td>pass</td>")) << "the default rule is replaced: " << html;
}

TEST(HtmlMarkdown, UnknownLinesAreKeptEscapedNeverDropped) {
  for (const std::string line : {"> a quote <x>", "1. numbered & more", "#nospace <h>", "| no rule <x> |",
                                 "*unclosed **bold <x>", "`unclosed <code>", "[not a link](", "<div>raw html</div>",
                                 "   indented <text>", "![no](closing"}) {
    const std::string html = Html("before\n\n" + line + "\n\nafter\n");
    const std::string escaped = EscapeHtml(line.substr(line.find_first_not_of(' ')));
    EXPECT_TRUE(Contains(html, escaped)) << line << "\n" << html;
    EXPECT_TRUE(Contains(html, "<p>before</p>") && Contains(html, "<p>after</p>")) << html;
    EXPECT_FALSE(Contains(html, "<div>") || Contains(html, "<x>") || Contains(html, "<h>")) << html;
  }
  // A table line among paragraph text, and a block that ends the paragraph.
  const std::string mixed = Html("text\n| a |\nmore\n- item\n");
  EXPECT_TRUE(Contains(mixed, "<p>text\n| a |\nmore</p>")) << mixed;
  EXPECT_TRUE(Contains(mixed, "<li>item</li>")) << mixed;
}

TEST(HtmlSvg, InlinedWithPrefixedIdsAndNoProlog) {
  const std::string s = InlineSvg(kSvg, "f1-");
  EXPECT_EQ(s.rfind("<svg", 0), 0u) << s;
  EXPECT_FALSE(Contains(s, "<?xml"));
  EXPECT_FALSE(Contains(s, "DOCTYPE"));
  EXPECT_TRUE(Contains(s, "id='f1-gpPt0'")) << s;
  EXPECT_TRUE(Contains(s, "xlink:href='#f1-gpPt0'")) << s;
  EXPECT_TRUE(Contains(s, "id=\"f1-c1\"")) << s;
  EXPECT_TRUE(Contains(s, "url(#f1-c1)")) << s;
  EXPECT_TRUE(Contains(s, "a&lt;b")) << "entities kept: " << s;
  EXPECT_EQ(s.substr(s.size() - 6), "</svg>");
}

TEST(HtmlSvg, RefusesWhatIsNotAPlainDrawing) {
  const std::string open = "<svg xmlns=\"http://www.w3.org/2000/svg\">";
  for (const std::string& bad : std::vector<std::string>{open + "<script>x()</script></svg>", open + "<foreignObject/></svg>",
                                "<svg onload=\"x()\"></svg>", open + "<image href=\"http://e.example/a.png\"/></svg>",
                                open + "<a href='https://e.example'>x</a></svg>",
                                open + "<rect style=\"fill:url(http://e.example/p)\"/></svg>", open + "<rect/>",
                                "no svg", open + "<svg></svg></svg>"}) {
    EXPECT_THROW(InlineSvg(bad, "p-"), Error) << bad;
  }
  EXPECT_NO_THROW(InlineSvg(open + "<text font-family=\"Sans\">ontology onset=1</text></svg>", "p-"));
}

TEST(HtmlReport, FiguresInlinedOnceFilesListedNoExternalReferences) {
  TempDir t;
  const fs::path& d = t.path();
  Write(d / "figures" / "case_a" / "path_xy.svg", kSvg);
  Write(d / "figures" / "case_a" / "path_xy.png", "png");
  Write(d / "figures" / "case_b" / "errors.svg", kSvg);
  Write(d / "figures" / "case_b" / "broken.svg", "<svg><script/></svg>");
  Write(d / "runs" / "case_a" / "pid" / "log.csv", "t\n");
  Write(d / "report.md", "x");
  Write(d / ".hidden", "x");
  HtmlReportOptions o;
  o.title = "Study <x>";
  o.render.base_dir = d;
  o.figure_dirs = {"figures"};
  o.list_subfolders = {"runs"};
  o.source_name = "report.md";
  const std::string page = RenderHtmlReport("# T\n\n![path_xy](figures/case_a/path_xy.png)\n\n| a | result |\n|---|---|\n| x | pass |\n", o);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_TRUE(Contains(page, "<title>Study &lt;x&gt;</title>"));
  EXPECT_EQ(Count(page, "<figure class=\"plot\""), 2u) << "path_xy in place, errors in the Figures section";
  EXPECT_EQ(Count(page, "<svg"), 2u);
  EXPECT_LT(page.find("id=\"figure-1\""), page.find("<td class=\"pass\">"));
  EXPECT_TRUE(Contains(page, "id='f1-gpPt0'") && Contains(page, "id='f2-gpPt0'"));
  EXPECT_TRUE(Contains(page, "<a href=\"figures/case_a/path_xy.png\">path_xy.png</a>"));
  EXPECT_TRUE(Contains(page, "class=\"missing\">Figure broken")) << "a refused SVG is named, not dropped";
  EXPECT_TRUE(Contains(page, "<a href=\"runs/case_a/\">runs/case_a/</a>"));
  EXPECT_TRUE(Contains(page, "<a href=\"report.md\">report.md</a>"));
  EXPECT_FALSE(Contains(page, ".hidden"));
  EXPECT_TRUE(Contains(page, "Content-Security-Policy"));
  // Nothing is fetched: no src attribute at all, no stylesheet link, and every http(s) string is
  // an SVG namespace.
  EXPECT_FALSE(Contains(page, "src="));
  EXPECT_FALSE(Contains(page, "<link"));
  EXPECT_FALSE(Contains(page, "<script"));
  EXPECT_EQ(Count(page, "http://") + Count(page, "https://"), Count(page, "xmlns=\"http://www.w3.org/2000/svg\"") +
                                                                 Count(page, "xmlns:xlink=\"http://www.w3.org/1999/xlink\""));
}

TEST(HtmlReport, WithoutPlotsSaysSo) {
  TempDir t;
  HtmlReportOptions o;
  o.render.base_dir = t.path();
  o.figure_dirs = {"figures"};
  o.plots = false;
  Write(t.path() / "figures" / "old.svg", kSvg);  // an earlier run's figure
  const std::string page = RenderHtmlReport("# T\n", o);
  EXPECT_TRUE(Contains(page, "Figures are off (--no-plots)"));
  EXPECT_FALSE(Contains(page, "<figure"));
  o.plots = true;
  EXPECT_EQ(Count(RenderHtmlReport("# T\n", o), "<figure"), 1u);
  fs::remove(t.path() / "figures" / "old.svg");
  EXPECT_TRUE(Contains(RenderHtmlReport("# T\n", o), "No figures: this report draws none"));
}

TEST(HtmlReport, WriteFailureThrows) {
  TempDir t;
  EXPECT_THROW(WriteHtmlReport(t.path() / "missing" / "report.html", "# x\n", {}), WriteError);
}

}  // namespace
}  // namespace uvtrack::output
