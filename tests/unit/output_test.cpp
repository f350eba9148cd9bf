// Tests of the output layer: log.csv writer/reader, the JSON writer and the gnuplot figures.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/types.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/output/json.hpp"
#include "uvtrack/output/plots.hpp"
#include "uvtrack/output/staging.hpp"
#include "uvtrack/sim/log.hpp"

namespace uvtrack::output {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("uvtrack_output_test_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// Runs `f`, expects uvtrack::Error and returns its message.
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected uvtrack::Error";
  return {};
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::size_t Count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (auto at = s.find(part); at != std::string::npos; at = s.find(part, at + part.size())) ++n;
  return n;
}

// The start of a curve drawn from column `column` of figure data file plotdata/<file> against t:
// "'plotdata/<file>' using 1:<its number>" (the scripts address columns by number, the file's
// header row names them).
std::string CurveOf(const fs::path& dir, const std::string& file, const std::string& column) {
  const std::string text = ReadFile(dir / "plotdata" / file);
  std::istringstream header(text.substr(0, text.find('\n')));
  std::string name;
  for (int k = 1; header >> name; ++k) {
    if (name == '"' + column + '"') return "'plotdata/" + file + "' using 1:" + std::to_string(k);
  }
  ADD_FAILURE() << file << " has no column " << column;
  return "(no column " + column + ")";
}

// ============================================================ CSV

TEST(OutputIntegrity, AFullDiskIsAWriteErrorForEveryWriter) {
  // /dev/full: every write fails with ENOSPC, as on a full disk. Each writer throws WriteError
  // (never downgraded to a warning by the runners), naming the file and the reason.
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  sim::Log log;
  const int c = log.AddColumn("t");
  for (int i = 0; i < 100000; ++i) log.Set(log.AppendRow(), c, 0.001 * i);
  try {
    output::WriteLogCsv(log, "/dev/full");
    ADD_FAILURE() << "no error";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_THROW(output::WriteTextFile("/dev/full", std::string(1 << 16, 'x')), WriteError);
}

TEST(OutputCsv, WritesTheDocumentedNumberFormat) {
  TempDir dir;
  const auto log = sim::Log::FromColumns({"t", "a", "b"}, {{0.0, 0.1, 2.0}, {-0.0, 1e300, 5e-324},
                                                            {std::numeric_limits<double>::quiet_NaN(),
                                                             std::numeric_limits<double>::infinity(),
                                                             -std::numeric_limits<double>::infinity()}});
  WriteLogCsv(log, dir.path() / "log.csv");
  EXPECT_EQ(ReadFile(dir.path() / "log.csv"), "t,a,b\n0,-0,nan\n0.1,1e+300,inf\n2,5e-324,-inf\n");
}

TEST(OutputCsv, RoundTripIsBitExact) {
  TempDir dir;
  const std::vector<double> values = {0.0,
                                      -0.0,
                                      0.1,
                                      -1.0 / 3.0,
                                      std::numbers::pi,
                                      std::numeric_limits<double>::max(),
                                      -std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::denorm_min(),
                                      -1e-310,
                                      123456789012345678.0,
                                      std::nextafter(1.0, 2.0),
                                      std::nextafter(1.0, 0.0),
                                      6.02214076e23,
                                      std::numeric_limits<double>::infinity(),
                                      -std::numeric_limits<double>::infinity()};
  std::vector<double> t(values.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.01 * static_cast<double>(i);
  std::vector<double> reversed(values.rbegin(), values.rend());
  const auto log = sim::Log::FromColumns({"t", "v", "err.pos"}, {t, values, reversed});
  WriteLogCsv(log, dir.path() / "a.csv");
  const sim::Log back = ReadLogCsv(dir.path() / "a.csv");
  ASSERT_EQ(back.names(), log.names());
  ASSERT_EQ(back.rows(), log.rows());
  for (int c = 0; c < log.num_columns(); ++c) {
    for (std::size_t r = 0; r < log.rows(); ++r) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(back.column(c)[r]), std::bit_cast<std::uint64_t>(log.column(c)[r]))
          << log.names()[c] << " row " << r << ": " << log.column(c)[r];
    }
  }
  // Reading and writing again reproduces the file byte for byte.
  WriteLogCsv(back, dir.path() / "b.csv");
  EXPECT_EQ(ReadFile(dir.path() / "a.csv"), ReadFile(dir.path() / "b.csv"));
}

TEST(OutputCsv, NanReadsBackAsNan) {
  TempDir dir;
  const auto log = sim::Log::FromColumns({"t", "x"}, {{0.0}, {-std::numeric_limits<double>::quiet_NaN()}});
  WriteLogCsv(log, dir.path() / "log.csv");
  EXPECT_EQ(ReadFile(dir.path() / "log.csv"), "t,x\n0,nan\n");  // one spelling whatever the sign bit
  EXPECT_TRUE(std::isnan(ReadLogCsv(dir.path() / "log.csv").column("x")[0]));
}

TEST(OutputCsv, ExcludesNonDeterministicColumns) {
  TempDir dir;
  sim::Log log;
  log.AddColumn("t");
  log.AddColumn("compute_ns", /*deterministic=*/false);
  log.AddColumn("x");
  for (int i = 0; i < 3; ++i) {
    const auto r = log.AppendRow();
    log.Set(r, 0, 0.5 * i);
    log.Set(r, 1, 1234.0 + i);
    log.Set(r, 2, -1.5 * i);
  }
  WriteLogCsv(log, dir.path() / "log.csv");
  EXPECT_EQ(ReadFile(dir.path() / "log.csv"), "t,x\n0,-0\n0.5,-1.5\n1,-3\n");
  const sim::Log back = ReadLogCsv(dir.path() / "log.csv");
  EXPECT_FALSE(back.has("compute_ns"));
  EXPECT_EQ(back.num_columns(), 2);
}

TEST(OutputCsv, QuotesHeaderNamesWithCommasOrQuotes) {
  TempDir dir;
  const auto log = sim::Log::FromColumns({"t", "tel.a,b", "tel.say \"hi\""}, {{1.0}, {2.0}, {3.0}});
  WriteLogCsv(log, dir.path() / "log.csv");
  EXPECT_EQ(ReadFile(dir.path() / "log.csv"), "t,\"tel.a,b\",\"tel.say \"\"hi\"\"\"\n1,2,3\n");
  EXPECT_EQ(ReadLogCsv(dir.path() / "log.csv").names(), log.names());
}

TEST(OutputCsv, RefusesNamesWithLineBreaks) {
  TempDir dir;
  const auto log = sim::Log::FromColumns({"t", "a\nb"}, {{1.0}, {2.0}});
  EXPECT_TRUE(Contains(ErrorOf([&] { WriteLogCsv(log, dir.path() / "log.csv"); }), "line break"));
}

TEST(OutputCsv, AcceptsCrLfBomAndHeaderOnlyFiles) {
  TempDir dir;
  WriteFile(dir.path() / "crlf.csv", "t,x\r\n0,1.5\r\n0.1,-2\r\n");
  const sim::Log a = ReadLogCsv(dir.path() / "crlf.csv");
  ASSERT_EQ(a.rows(), 2u);
  EXPECT_EQ(a.column("x")[0], 1.5);
  EXPECT_EQ(a.column("x")[1], -2.0);
  WriteFile(dir.path() / "bom.csv", "\xEF\xBB\xBFt,x\n1,2\n");
  EXPECT_EQ(ReadLogCsv(dir.path() / "bom.csv").names(), (std::vector<std::string>{"t", "x"}));
  WriteFile(dir.path() / "header.csv", "t,x,y\n");
  const sim::Log b = ReadLogCsv(dir.path() / "header.csv");
  EXPECT_EQ(b.rows(), 0u);
  EXPECT_EQ(b.num_columns(), 3);
}

TEST(OutputCsv, MalformedFilesFailWithFileAndLine) {
  TempDir dir;
  struct Case {
    std::string text;
    std::string where;  // ":<line>:"
    std::string what;
  };
  const std::vector<Case> cases = {
      {"t,x\n0,1\n1\n", ":3:", "expected 2 fields, found 1"},
      {"t,x\n0,1,2\n", ":2:", "expected 2 fields, found 3"},
      {"t,x\n0,1\n2,abc\n", ":3:", "column 'x' (field 2): 'abc' is not a number"},
      {"t,x\n0,1.5x\n", ":2:", "'1.5x' is not a number"},
      {"t,x\n0, 1\n", ":2:", "' 1' is not a number"},
      {"t,x\n0,\n", ":2:", "empty field for column 'x'"},
      {"t,x\n,1\n", ":2:", "empty field for column 't'"},
      {"t,x\n0,1e999\n", ":2:", "out of the range of double"},
      {"t,x\n0,1\n\n1,2\n", ":3:", "blank line"},
      {"t,x,t\n", ":1:", "duplicate column name 't'"},
      {"t,,x\n", ":1:", "empty column name (header field 2)"},
      {"t,x,\n", ":1:", "empty column name (header field 3)"},
      {"\"t,x\n", ":1:", "unterminated"},
      {"\n0,1\n", ":1:", "empty header row"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path p = dir.path() / ("bad" + std::to_string(i) + ".csv");
    WriteFile(p, cases[i].text);
    const std::string msg = ErrorOf([&] { ReadLogCsv(p); });
    EXPECT_TRUE(Contains(msg, p.string() + cases[i].where)) << "case " << i << ": " << msg;
    EXPECT_TRUE(Contains(msg, cases[i].what)) << "case " << i << ": " << msg;
  }
  WriteFile(dir.path() / "empty.csv", "");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadLogCsv(dir.path() / "empty.csv"); }), "empty file"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadLogCsv(dir.path() / "missing.csv"); }),
                       (dir.path() / "missing.csv").string()));
}

// ============================================================ JSON

TEST(OutputJson, EscapesStrings) {
  EXPECT_EQ(Json("a\"b\\c/\n\t\r\b\f\x01\x1f\x7f").Dump(),
            "\"a\\\"b\\\\c/\\n\\t\\r\\b\\f\\u0001\\u001f\x7f\"");
  // Valid UTF-8 passes through unchanged.
  EXPECT_EQ(Json("\xCF\x84 = 5 N \xE2\x80\x94 \xF0\x9F\x8C\x8A").Dump(), "\"\xCF\x84 = 5 N \xE2\x80\x94 \xF0\x9F\x8C\x8A\"");
  EXPECT_EQ(Json(std::string("a\0b", 3)).Dump(), "\"a\\u0000b\"");
}

TEST(OutputJson, ReplacesInvalidUtf8) {
  const std::string r = "\xEF\xBF\xBD";
  EXPECT_EQ(Json("\xFF").Dump(), "\"" + r + "\"");
  EXPECT_EQ(Json("x\xC3").Dump(), "\"x" + r + "\"");                    // truncated sequence
  EXPECT_EQ(Json("\xC0\xAF").Dump(), "\"" + r + r + "\"");              // overlong '/'
  EXPECT_EQ(Json("\xED\xA0\x80").Dump(), "\"" + r + r + r + "\"");      // UTF-16 surrogate
  EXPECT_EQ(Json("\xF4\x90\x80\x80").Dump(), "\"" + r + r + r + r + "\"");  // beyond U+10FFFF
}

TEST(OutputJson, NonFiniteNumbersAreNull) {
  Json a = Json::Array();
  a.Push(std::numeric_limits<double>::quiet_NaN())
      .Push(std::numeric_limits<double>::infinity())
      .Push(-std::numeric_limits<double>::infinity())
      .Push(1.5);
  EXPECT_EQ(a.Dump(0), "[null,null,null,1.5]");
}

TEST(OutputJson, NumbersAreExact) {
  EXPECT_EQ(Json(0.1).Dump(), "0.1");
  EXPECT_EQ(Json(-0.0).Dump(), "-0");
  EXPECT_EQ(Json(1e300).Dump(), "1e+300");
  EXPECT_EQ(Json(2.0).Dump(), "2");
  EXPECT_EQ(Json(-5).Dump(), "-5");
  EXPECT_EQ(Json(std::numeric_limits<std::int64_t>::min()).Dump(), "-9223372036854775808");
  EXPECT_EQ(Json(std::numeric_limits<std::uint64_t>::max()).Dump(), "18446744073709551615");
  EXPECT_EQ(Json(std::size_t{7}).Dump(), "7");
  EXPECT_EQ(Json(true).Dump(), "true");
  EXPECT_EQ(Json(nullptr).Dump(), "null");
  EXPECT_EQ(Json().Dump(), "null");
  for (double v : {1.0 / 3.0, std::numbers::pi, 5e-324, 1.7976931348623157e308, -2.5e-7}) {
    const std::string s = Json(v).Dump();
    double back = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), back);
    ASSERT_EQ(r.ptr, s.data() + s.size()) << s;
    EXPECT_EQ(back, v) << s;
  }
}

TEST(OutputJson, PrettyPrintsNestedValues) {
  Json nested = Json::Object();
  nested.Set("ok", true).Set("none", nullptr);
  Json doc = Json::Object();
  doc.Set("name", "run \"A\"")
      .Set("values", Json::Array({1.0, 2.5}))
      .Set("empty_object", Json::Object())
      .Set("empty_array", Json::Array())
      .Set("nested", nested)
      .Set("rows", std::size_t{3});
  EXPECT_EQ(doc.Dump(),
            "{\n"
            "  \"name\": \"run \\\"A\\\"\",\n"
            "  \"values\": [\n"
            "    1,\n"
            "    2.5\n"
            "  ],\n"
            "  \"empty_object\": {},\n"
            "  \"empty_array\": [],\n"
            "  \"nested\": {\n"
            "    \"ok\": true,\n"
            "    \"none\": null\n"
            "  },\n"
            "  \"rows\": 3\n"
            "}");
  EXPECT_EQ(doc.Dump(0),
            "{\"name\":\"run \\\"A\\\"\",\"values\":[1,2.5],\"empty_object\":{},\"empty_array\":[],"
            "\"nested\":{\"ok\":true,\"none\":null},\"rows\":3}");
  EXPECT_EQ(doc.Dump(4).substr(0, 15), "{\n    \"name\": \"");
}

TEST(OutputJson, KeysKeepInsertionOrderAndSetReplaces) {
  Json o = Json::Object();
  o.Set("b", 1).Set("a", 2).Set("c", 3).Set("a", "two");
  EXPECT_EQ(o.size(), 3u);
  EXPECT_EQ(o.Dump(0), "{\"b\":1,\"a\":\"two\",\"c\":3}");
  ASSERT_NE(o.Find("a"), nullptr);
  EXPECT_EQ(o.Find("a")->type(), Json::Type::kString);
  EXPECT_EQ(o.Find("zzz"), nullptr);
}

TEST(OutputJson, MisuseThrows) {
  Json o = Json::Object();
  Json a = Json::Array();
  Json n = 1.0;
  EXPECT_TRUE(Contains(ErrorOf([&] { o.Push(1); }), "not an array"));
  EXPECT_TRUE(Contains(ErrorOf([&] { a.Set("k", 1); }), "not an object"));
  EXPECT_TRUE(Contains(ErrorOf([&] { n.Set("k", 1); }), "not an object"));
  a.Push(1);
  EXPECT_EQ(a.at(0).Dump(), "1");
  EXPECT_TRUE(Contains(ErrorOf([&] { a.at(1); }), "out of range"));
}

TEST(OutputJson, WritesFileWithTrailingNewline) {
  TempDir dir;
  Json o = Json::Object();
  o.Set("rms", 0.25);
  WriteJsonFile(o, dir.path() / "metrics.json");
  EXPECT_EQ(ReadFile(dir.path() / "metrics.json"), "{\n  \"rms\": 0.25\n}\n");
  EXPECT_TRUE(Contains(ErrorOf([&] { WriteJsonFile(o, dir.path() / "no_such_dir" / "m.json"); }), "no_such_dir"));
}

// ============================================================ plot data thinning

TEST(OutputPlots, StrideRowsKeepsEndsAndBound) {
  EXPECT_EQ(StrideRows(10, 4), (std::vector<std::size_t>{0, 3, 6, 9}));
  EXPECT_EQ(StrideRows(11, 4), (std::vector<std::size_t>{0, 4, 8, 10}));
  EXPECT_EQ(StrideRows(3, 5), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(StrideRows(0, 5).empty());
  for (std::size_t n : {2u, 5u, 999u, 1000u, 1001u, 12345u, 100000u}) {
    for (std::size_t m : {2u, 3u, 7u, 1000u}) {
      const auto rows = StrideRows(n, m);
      ASSERT_LE(rows.size(), m) << n << " " << m;
      EXPECT_EQ(rows.front(), 0u);
      EXPECT_EQ(rows.back(), n - 1);
      for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_LT(rows[i - 1], rows[i]);
    }
  }
}

TEST(OutputPlots, EnvelopeThinningKeepsExtremesAndShape) {
  const std::size_t n = 100001;
  std::vector<double> t(n), chatter(n), up(n), down(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 1e-3 * static_cast<double>(i);
    chatter[i] = (i % 2 == 0) ? 1.0 : -1.0;  // sliding-mode chattering at the sample rate
    up[i] = 2.0 * t[i];
    down[i] = -3.0 * t[i];
  }
  chatter[54321] = 10.0;  // a single-sample spike
  const auto log = sim::Log::FromColumns({"t", "chatter", "up", "down"}, {t, chatter, up, down});
  const sim::Log thin = ThinEnvelope(log, {"chatter", "up", "down"}, 5000);
  ASSERT_LE(thin.rows(), 5000u);
  ASSERT_GE(thin.rows(), 4000u);
  const auto& tt = thin.column("t");
  EXPECT_EQ(tt.front(), t.front());
  EXPECT_EQ(tt.back(), t.back());
  for (std::size_t i = 1; i < tt.size(); ++i) ASSERT_LE(tt[i - 1], tt[i]);
  const auto& c = thin.column("chatter");
  EXPECT_EQ(*std::max_element(c.begin(), c.end()), 10.0);
  EXPECT_EQ(*std::min_element(c.begin(), c.end()), -1.0);
  // Every bucket of the chattering signal spans [-1, 1] (or the spike): the band stays filled.
  for (std::size_t i = 0; i + 1 < c.size(); i += 2) EXPECT_LT(std::min(c[i], c[i + 1]), 0.0) << i;
  // Monotone signals keep their exact values at the thinned times (extremes in time order).
  for (std::size_t i = 0; i < thin.rows(); ++i) {
    EXPECT_EQ(thin.column("up")[i], 2.0 * tt[i]);
    EXPECT_EQ(thin.column("down")[i], -3.0 * tt[i]);
  }
}

TEST(OutputPlots, EnvelopeThinningMarksNanBucketsAndCopiesShortLogs) {
  const std::size_t n = 1000;
  std::vector<double> t(n), v(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i);
  v[500] = std::numeric_limits<double>::quiet_NaN();
  const auto log = sim::Log::FromColumns({"t", "v"}, {t, v});
  const sim::Log thin = ThinEnvelope(log, {"v"}, 100);  // buckets of 20 rows -> 100 rows
  ASSERT_EQ(thin.rows(), 100u);
  int nan_rows = 0;
  for (double x : thin.column("v")) nan_rows += std::isnan(x) ? 1 : 0;
  EXPECT_EQ(nan_rows, 2);  // the one bucket holding row 500
  const sim::Log same = ThinEnvelope(log, {"v"}, 1000);
  EXPECT_EQ(same.rows(), n);
  EXPECT_TRUE(std::isnan(same.column("v")[500]));
  EXPECT_TRUE(Contains(ErrorOf([&] { ThinEnvelope(log, {"w"}, 100); }), "'w'"));
}

// ============================================================ figures

// Synthetic helix-tracking log with every column the figures read. `ref_shift` moves the
// reference north; `err0` scales the decaying initial error. Roll (K) is never actuated.
sim::Log SyntheticRun(std::size_t n, double err0, double ref_shift) {
  std::vector<std::string> names = {"t", "x", "y", "z", "phi", "theta", "psi"};
  for (auto s : kNuNames) names.emplace_back(s);
  for (auto s : kEtaNames) names.push_back("ref." + std::string(s));
  for (auto s : kNuNames) names.push_back("ref." + std::string(s));
  for (auto s : kEtaNames) names.push_back("err." + std::string(s));
  names.emplace_back("err.pos");
  names.emplace_back("err.att");
  for (auto s : kTauNames) names.push_back("tau_cmd." + std::string(s));
  for (auto s : kTauNames) names.push_back("tau." + std::string(s));
  names.emplace_back("tel.theta_hat.0");
  names.emplace_back("tel.theta_hat.1");
  std::vector<std::vector<double>> cols(names.size(), std::vector<double>(n, 0.0));
  auto col = [&](const std::string& name) -> std::vector<double>& {
    return cols[std::find(names.begin(), names.end(), name) - names.begin()];
  };
  const double R = 5.0, w = 0.2, climb = 0.05, dt = 0.01;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = dt * static_cast<double>(i);
    const double decay = err0 * std::exp(-t / 4.0);
    col("t")[i] = t;
    col("ref.x")[i] = ref_shift + R * std::cos(w * t);
    col("ref.y")[i] = R * std::sin(w * t);
    col("ref.z")[i] = 2.0 + climb * t;
    col("ref.psi")[i] = w * t + std::numbers::pi / 2;
    col("ref.u")[i] = R * w;
    col("ref.r")[i] = w;
    col("x")[i] = col("ref.x")[i] - decay;
    col("y")[i] = col("ref.y")[i] + 0.5 * decay;
    col("z")[i] = col("ref.z")[i] - 0.2 * decay;
    col("psi")[i] = col("ref.psi")[i] - 0.1 * decay;
    col("u")[i] = R * w * (1.0 - 0.3 * decay);
    col("r")[i] = w * (1.0 + 0.2 * decay);
    for (const char* e : {"x", "y", "z", "psi"}) {
      col(std::string("err.") + e)[i] = col(std::string("ref.") + e)[i] - col(e)[i];
    }
    col("err.pos")[i] = std::hypot(col("err.x")[i], col("err.y")[i], col("err.z")[i]);
    col("err.att")[i] = std::abs(col("err.psi")[i]);
    const double chatter = (i % 2 == 0) ? 1.0 : -1.0;
    col("tau_cmd.X")[i] = 40.0 * decay + 5.0 * chatter;
    col("tau_cmd.Y")[i] = -20.0 * decay;
    col("tau_cmd.Z")[i] = 10.0 * decay;
    col("tau_cmd.N")[i] = 3.0 * decay;
    for (const char* f : {"X", "Y", "Z", "N"}) {
      col(std::string("tau.") + f)[i] = std::clamp(col(std::string("tau_cmd.") + f)[i], -30.0, 30.0);
    }
    col("tel.theta_hat.0")[i] = 12.0 * (1.0 - std::exp(-t / 10.0));
    col("tel.theta_hat.1")[i] = -3.0 * (1.0 - std::exp(-t / 5.0));
  }
  return sim::Log::FromColumns(std::move(names), std::move(cols));
}

// `log` with columns appended.
sim::Log WithColumns(const sim::Log& log, const std::vector<std::pair<std::string, std::vector<double>>>& extra) {
  std::vector<std::string> names = log.names();
  std::vector<std::vector<double>> cols;
  for (int c = 0; c < log.num_columns(); ++c) cols.push_back(log.column(c));
  for (const auto& [name, values] : extra) {
    names.push_back(name);
    cols.push_back(values);
  }
  return sim::Log::FromColumns(std::move(names), std::move(cols));
}

// Thruster channels as the simulator logs them: act.<name> (applied thrust, N) and, with a
// reversal gate, act.<name>.cmd (held command); `T1` saturates at +-30 N, its command does not.
sim::Log WithThrusters(const sim::Log& log, bool commands) {
  const auto& t = log.column("t");
  std::vector<double> f1(t.size()), f2(t.size()), c1(t.size()), c2(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    c1[i] = 45.0 * std::cos(0.5 * t[i]);
    f1[i] = std::clamp(c1[i], -30.0, 30.0);
    c2[i] = std::clamp(-12.0 * std::sin(0.3 * t[i]), -10.0, 10.0);
    f2[i] = std::abs(c2[i]) < 5.0 ? 0.0 : c2[i];  // reversal stiction
  }
  std::vector<std::pair<std::string, std::vector<double>>> extra = {{"act.T1", f1}, {"act.surge_port", f2}};
  if (commands) {
    extra.emplace_back("act.T1.cmd", c1);
    extra.emplace_back("act.surge_port.cmd", c2);
  }
  return WithColumns(log, extra);
}

// current.n, .e, .d = north + a sinusoid east, constant down.
sim::Log WithCurrent(const sim::Log& log, double north, double east_amplitude, double down) {
  const auto& t = log.column("t");
  std::vector<double> n(t.size(), north), e(t.size()), d(t.size(), down);
  for (std::size_t i = 0; i < t.size(); ++i) e[i] = east_amplitude * std::sin(t[i]);
  return WithColumns(log, {{"current.n", n}, {"current.e", e}, {"current.d", d}});
}

constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

void ExpectImages(const fs::path& dir, const std::string& base) {
  const std::string png = ReadFile(dir / (base + ".png"));
  ASSERT_GT(png.size(), 1000u) << base;
  EXPECT_EQ(std::memcmp(png.data(), kPngSignature, 8), 0) << base;
  const std::string svg = ReadFile(dir / (base + ".svg"));
  EXPECT_TRUE(Contains(svg, "<svg")) << base;
  EXPECT_TRUE(fs::exists(dir / (base + ".gp"))) << base;
}

std::size_t DataRows(const fs::path& file) {
  const std::string s = ReadFile(file);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')) - 1;  // minus the header
}

TEST(OutputPlots, WritesEveryFigureAsPngAndSvg) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (with pngcairo and svg) is not available";
  TempDir dir;
  const sim::Log a = WithCurrent(WithThrusters(SyntheticRun(3001, 1.0, 0.0), true), 0.14, 0.0, 0.0);
  const sim::Log b = WithCurrent(WithThrusters(SyntheticRun(3001, 2.0, 0.0), true), 0.14, 0.0, 0.0);
  PlotOptions opt;
  opt.title = "helix_test";
  opt.max_points = 1000;  // below the log length: the plot data is thinned
  const auto images = WritePlots({{"controller_a", &a}, {"controller_b", &b}}, dir.path(), opt);
  EXPECT_EQ(images.size(), 2 * AllFigures().size());
  for (Figure f : AllFigures()) ExpectImages(dir.path(), std::string(ToString(f)));
  for (const auto& img : images) EXPECT_TRUE(fs::exists(img)) << img;
  // Plot data is thinned to the bound, the log is not: max_points rows for a path or a
  // one-column grid of panels, max_points / 2 for a two-column grid (panels half as wide).
  const std::vector<std::pair<const char*, std::size_t>> thinned = {
      {"run1_path.dat", 1},          {"run2_path.dat", 1},      {"run1_control_inputs.dat", 2},
      {"run2_velocities.dat", 2},    {"run1_actuators.dat", 1}, {"run2_current.dat", 1},
      {"run1_position_errors.dat", 2}, {"run2_attitude_errors.dat", 1}};
  for (const auto& [file, grid_columns] : thinned) {
    const std::size_t rows = DataRows(dir.path() / "plotdata" / file);
    EXPECT_LE(rows, opt.max_points / grid_columns) << file;
    EXPECT_GE(rows, opt.max_points / grid_columns / 2) << file;
  }
  EXPECT_EQ(a.rows(), 3001u);

  // Roll is zero in both runs: no K panel. The others are drawn applied and commanded.
  const std::string control = ReadFile(dir.path() / "control_inputs.gp");
  const auto curve = [&](const std::string& column) {
    return CurveOf(dir.path(), "run1_control_inputs.dat", column) + " with";
  };
  EXPECT_FALSE(Contains(control, curve("tau.K")));
  EXPECT_FALSE(Contains(control, curve("tau_cmd.K")));
  for (const char* f : {"X", "Y", "Z", "N"}) {
    EXPECT_TRUE(Contains(control, curve(std::string("tau.") + f))) << f;
    EXPECT_TRUE(Contains(control, curve(std::string("tau_cmd.") + f))) << f;
  }
  // Every script addresses its data by column number (twice as fast in gnuplot as by name) and
  // skips the header row that names the columns for people.
  for (Figure f : AllFigures()) {
    const std::string script = ReadFile(dir.path() / (std::string(ToString(f)) + ".gp"));
    EXPECT_FALSE(Contains(script, "using '")) << ToString(f);
    EXPECT_TRUE(Contains(script, "set datafile columnheaders")) << ToString(f);
  }
  // Both runs share the reference: it is drawn once per path figure.
  const std::string path = ReadFile(dir.path() / "path3d.gp");
  EXPECT_EQ(Count(path, "title 'reference'"), 1u);
  EXPECT_TRUE(Contains(path, "title 'controller_a' noenhanced"));
  EXPECT_TRUE(Contains(path, "title 'controller_b' noenhanced"));
}

TEST(OutputPlots, AGroupedProcessDrawsTheSameImagesAsOneEach) {
  // WritePlots draws several images per gnuplot process (at most one SVG each: the svg terminal
  // carries a colour attribute from one image into the next). Every image must be byte-identical
  // to the one its script draws in a gnuplot of its own, whatever plot_jobs is.
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (with pngcairo and svg) is not available";
  TempDir dir;
  const sim::Log a = WithCurrent(WithThrusters(SyntheticRun(3001, 1.0, 0.0), true), 0.14, 0.05, 0.0);
  const sim::Log b = WithCurrent(WithThrusters(SyntheticRun(3001, 2.0, 0.5), false), 0.14, 0.05, 0.0);
  for (unsigned jobs : {1u, 2u, 3u}) {
    PlotOptions opt;
    opt.plot_jobs = jobs;
    opt.max_points = 1000;
    const fs::path grouped = dir.path() / ("grouped" + std::to_string(jobs));
    const auto images = WritePlots({{"a", &a}, {"b", &b}}, grouped, opt);
    ASSERT_EQ(images.size(), 2 * AllFigures().size());
    const fs::path alone = dir.path() / ("alone" + std::to_string(jobs));
    fs::copy(grouped, alone, fs::copy_options::recursive);
    for (const auto& img : images) fs::remove(alone / img.filename());
    for (Figure f : AllFigures()) {
      for (const char* format : {"png", "svg"}) {
        const std::string cmd = "cd '" + alone.string() + "' && gnuplot -e \"formats='" + format + "'\" " +
                                std::string(ToString(f)) + ".gp > /dev/null 2>&1";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      }
    }
    for (const auto& img : images) {
      EXPECT_EQ(ReadFile(img), ReadFile(alone / img.filename())) << img << " with plot_jobs " << jobs;
    }
  }
}

TEST(OutputPlots, ControlInputsScaleToTheAppliedForceAndShowLimitsAndTheMetricWindow) {
  // Issue 14 item 14: commanded spikes (here up to 45 N, chattering) must not flatten the applied
  // force (clipped at +-30 N): each panel's y range spans the applied force and the actuation
  // limits, which are drawn; the metric window's ends are drawn on every time series; overlaid
  // runs get decreasing line widths, so the first stays visible under the second.
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (with pngcairo and svg) is not available";
  TempDir dir;
  const sim::Log a = SyntheticRun(3001, 1.0, 0.0);
  const sim::Log b = SyntheticRun(3001, 1.0, 0.0);
  PlotOptions opt;
  opt.figures = {Figure::kControlInputs, Figure::kPositionErrors};
  opt.tau_min.fill(-30.0);
  opt.tau_max.fill(30.0);
  opt.tau_min[5] = -std::numeric_limits<double>::infinity();  // yaw unlimited below: no line
  opt.window_from = 10.0;
  opt.window_to = 1e6;  // beyond the run: not drawn
  WritePlots({{"tanh", &a}, {"sign", &b}}, dir.path(), opt);
  const std::string control = ReadFile(dir.path() / "control_inputs.gp");
  // X: applied in [-30, 30] (commanded beyond), limits +-30: range [-30 - 4.8, 30 + 4.8].
  EXPECT_TRUE(Contains(control, "set yrange [-34.8:34.8]")) << control;
  EXPECT_TRUE(Contains(control, "first 30 to graph 1, first 30 nohead")) << control;
  EXPECT_TRUE(Contains(control, "first -30 to graph 1, first -30 nohead")) << control;
  EXPECT_EQ(Count(control, "first -30 to graph 1"), 3u) << "X, Y, Z have a lower limit, N has none";
  EXPECT_EQ(Count(control, "set arrow from first 10, graph 0 to first 10, graph 1"), 4u) << "window start, 4 panels";
  EXPECT_FALSE(Contains(control, "first 1000000, graph 0")) << control;
  EXPECT_TRUE(Contains(control, "lw 3")) << "the first run widest";
  EXPECT_TRUE(Contains(control, "lw 1.2")) << "the last run thinnest";
  const std::string errors = ReadFile(dir.path() / "position_errors.gp");
  EXPECT_EQ(Count(errors, "set arrow from first 10, graph 0"), 4u);
  EXPECT_FALSE(Contains(errors, "set yrange")) << "only the control inputs are rescaled";
}

TEST(OutputPlots, ActuatorsFigureHasAPanelPerChannelWithItsCommandAndLimits) {
  // Issue 14 item 14: one panel per thruster; the held command (act.<name>.cmd) dashed on its
  // thruster's panel; the range spans the applied thrust, the commands cut off at the limits and
  // the limits (drawn); a run without actuator channels is left out; names are not enhanced text.
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (with pngcairo and svg) is not available";
  TempDir dir;
  const sim::Log a = WithThrusters(SyntheticRun(3001, 1.0, 0.0), true);
  const sim::Log b = WithThrusters(SyntheticRun(3001, 2.0, 0.0), false);
  const sim::Log c = SyntheticRun(3001, 1.5, 0.0);  // no act.* columns
  PlotOptions opt;
  opt.figures = {Figure::kActuators};
  opt.channel_limits = {{"T1", -30.0, 30.0}, {"unknown", -1.0, 1.0}};
  opt.window_from = 10.0;
  opt.max_points = 1000;
  const auto images = WritePlots({{"gate", &a}, {"ideal", &b}, {"none", &c}}, dir.path(), opt);
  ASSERT_EQ(images.size(), 2u);
  ExpectImages(dir.path(), "actuators");
  const std::string script = ReadFile(dir.path() / "actuators.gp");
  EXPECT_TRUE(Contains(script, "set ylabel 'T1 (N)' noenhanced")) << script;
  EXPECT_TRUE(Contains(script, "set ylabel 'surge_port (N)' noenhanced")) << script;
  EXPECT_EQ(Count(script, "# panel "), 2u) << "the .cmd channels share their thruster's panel";
  // T1: applied within +-30 (the limits), commands up to 45 cut off: [-30 - 4.8, 30 + 4.8].
  EXPECT_TRUE(Contains(script, "set yrange [-34.8:34.8]")) << script;
  EXPECT_EQ(Count(script, "first 30 to graph 1, first 30 nohead"), 1u) << "only T1 has limits";
  // surge_port has no limits: applied and command span [-10, 10].
  EXPECT_TRUE(Contains(script, "set yrange [-11.6:11.6]")) << script;
  EXPECT_EQ(Count(script, CurveOf(dir.path(), "run1_actuators.dat", "act.T1.cmd") + " with lines lt 1"), 1u);
  EXPECT_FALSE(Contains(ReadFile(dir.path() / "plotdata" / "run2_actuators.dat"), "act.T1.cmd"));
  EXPECT_FALSE(Contains(script, "'ideal commanded'")) << "run 'ideal' logs no commands";
  EXPECT_EQ(Count(script, CurveOf(dir.path(), "run2_actuators.dat", "act.T1") + " with lines lt 2"), 1u);
  EXPECT_TRUE(Contains(script, "title 'gate applied' noenhanced"));
  EXPECT_TRUE(Contains(script, "title 'gate commanded' noenhanced"));
  EXPECT_TRUE(Contains(script, "title 'ideal applied' noenhanced"));
  EXPECT_FALSE(Contains(script, "run3_actuators")) << "run 'none' has no channels";
  EXPECT_FALSE(fs::exists(dir.path() / "plotdata" / "run3_actuators.dat"));
  EXPECT_LE(DataRows(dir.path() / "plotdata" / "run1_actuators.dat"), opt.max_points);
  EXPECT_EQ(Count(script, "set arrow from first 10, graph 0 to first 10, graph 1"), 2u) << "window, 2 panels";
  EXPECT_TRUE(Contains(script, "lw 3")) << "three runs: the first widest";
  EXPECT_TRUE(Contains(ReadFile(dir.path() / "actuators.gp"), "held command"));
}

TEST(OutputPlots, ActuatorsFigureIsSkippedWithoutOwnChannels) {
  // No act.* columns, or only the generalized-force actuation's copies of tau.*: no figure, no
  // error, even when selected alone.
  TempDir dir;
  const sim::Log none = SyntheticRun(200, 1.0, 0.0);
  const sim::Log copies = WithColumns(none, {{"act.X", none.column("tau.X")}, {"act.N", none.column("tau.N")}});
  PlotOptions opt;
  opt.figures = {Figure::kActuators};
  EXPECT_TRUE(WritePlots({{"a", &none}, {"b", &copies}}, dir.path(), opt).empty());
  EXPECT_FALSE(fs::exists(dir.path() / "actuators.gp"));
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (with pngcairo and svg) is not available";
  // A channel named after a DOF that is not a copy of tau.* is drawn, in N m for a moment.
  auto other = none.column("tau.N");
  other[10] += 1.0;
  const sim::Log own = WithColumns(none, {{"act.N", other}});
  EXPECT_EQ(WritePlots({{"own", &own}}, dir.path(), opt).size(), 2u);
  EXPECT_TRUE(Contains(ReadFile(dir.path() / "actuators.gp"), "set ylabel 'N (N m)' noenhanced"));
  opt.channel_limits = {{"T1", 1.0, -1.0}};
  EXPECT_TRUE(Contains(ErrorOf([&] { WritePlots({{"own", &own}}, dir.path(), opt); }), "'T1' are inverted"));
}

TEST(OutputPlots, CurrentFigureOnlyForANonZeroCurrent) {
  TempDir dir;
  const sim::Log still = WithCurrent(SyntheticRun(500, 1.0, 0.0), 0.0, 0.0, 0.0);
  PlotOptions opt;
  opt.figures = {Figure::kCurrent};
  EXPECT_TRUE(WritePlots({{"still", &still}}, dir.path(), opt).empty());
  EXPECT_FALSE(fs::exists(dir.path() / "current.gp"));
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (with pngcairo and svg) is not available";

  // A constant north-east current: compass directions (45 deg), speed 0.2 m/s.
  const sim::Log ne = WithColumns(SyntheticRun(500, 1.0, 0.0),
                                  {{"current.n", std::vector<double>(500, 0.12)},
                                   {"current.e", std::vector<double>(500, 0.12)},
                                   {"current.d", std::vector<double>(500, 0.0)}});
  const sim::Log none = SyntheticRun(500, 1.0, 0.0);  // no current columns: left out
  opt.window_from = 2.0;
  const auto images = WritePlots({{"still", &still}, {"ne", &ne}, {"none", &none}}, dir.path(), opt);
  ASSERT_EQ(images.size(), 2u);
  ExpectImages(dir.path(), "current");
  std::string script = ReadFile(dir.path() / "current.gp");
  EXPECT_TRUE(Contains(script, "set yrange [0:360]")) << script;
  EXPECT_TRUE(Contains(script, "\"90 E\" 90")) << script;
  EXPECT_EQ(Count(script, "set yrange [*<0:0<*]"), 2u) << "the components include zero";
  EXPECT_FALSE(Contains(script, "'current.d'")) << "zero in every run: left out";
  EXPECT_TRUE(Contains(script, "title 'still' noenhanced"));
  EXPECT_TRUE(Contains(script, "title 'ne' noenhanced"));
  EXPECT_FALSE(Contains(script, "run3_current"));
  EXPECT_FALSE(fs::exists(dir.path() / "plotdata" / "run3_current.dat"));
  EXPECT_EQ(Count(script, "set arrow from first 2, graph 0"), 4u) << "north, speed, east, direction";
  const std::string data = ReadFile(dir.path() / "plotdata" / "run2_current.dat");
  EXPECT_TRUE(Contains(data, "\"current.speed\" \"current.direction\"")) << data.substr(0, 200);
  EXPECT_TRUE(Contains(data, " 0.1697056275 45\n")) << data.substr(0, 200);
  // Still water has no direction: a gap.
  EXPECT_TRUE(Contains(ReadFile(dir.path() / "plotdata" / "run1_current.dat"), " 0 NaN\n"));

  // A current that swings about north would wrap at 0/360: directions in (-180, 180] instead.
  const sim::Log swing = WithCurrent(SyntheticRun(1000, 1.0, 0.0), 0.2, 0.05, 0.01);
  WritePlots({{"swing", &swing}}, dir.path(), opt);
  script = ReadFile(dir.path() / "current.gp");
  EXPECT_TRUE(Contains(script, "set yrange [-180:180]")) << script;
  EXPECT_TRUE(Contains(script, "\"-90 W\" -90")) << script;
  EXPECT_TRUE(Contains(script, CurveOf(dir.path(), "run1_current.dat", "current.d"))) << "a vertical current is drawn";
}

TEST(OutputPlots, DifferentReferencesAreEachDrawn) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (with pngcairo and svg) is not available";
  TempDir dir;
  const sim::Log a = SyntheticRun(500, 1.0, 0.0);
  const sim::Log b = SyntheticRun(500, 1.0, 0.5);
  PlotOptions opt;
  opt.figures = {Figure::kPathXy};
  opt.svg = false;
  const auto images = WritePlots({{"A", &a}, {"B", &b}}, dir.path(), opt);
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0], dir.path() / "path_xy.png");
  EXPECT_FALSE(fs::exists(dir.path() / "path_xy.svg"));
  const std::string script = ReadFile(dir.path() / "path_xy.gp");
  EXPECT_TRUE(Contains(script, "title 'reference (A)'"));
  EXPECT_TRUE(Contains(script, "title 'reference (B)'"));
  EXPECT_FALSE(fs::exists(dir.path() / "path3d.gp"));
}

TEST(OutputPlots, TelemetryPlotWithReferenceLines) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (with pngcairo and svg) is not available";
  TempDir dir;
  const sim::Log a = SyntheticRun(3000, 1.0, 0.0);
  TelemetryPlot tp;
  tp.name = "parameter_estimates";
  tp.title = "adaptive estimates";
  tp.columns = {"tel.theta_hat.0", "tel.theta_hat.1"};
  tp.panels = true;
  tp.reference_lines = {{"true m_11", 12.0, "tel.theta_hat.0"}, {"true d_11", -3.0, "tel.theta_hat.1"}};
  const auto images = WriteTelemetryPlot({{"mrac", &a}}, dir.path(), tp, PlotOptions{});
  EXPECT_EQ(images.size(), 2u);
  ExpectImages(dir.path(), "parameter_estimates");
  const std::string script = ReadFile(dir.path() / "parameter_estimates.gp");
  EXPECT_EQ(Count(script, "title 'true m_11'"), 1u);  // only in its own panel
  EXPECT_EQ(Count(script, "title 'true d_11'"), 1u);
  EXPECT_TRUE(Contains(script, "-3 with lines"));
  EXPECT_TRUE(fs::exists(dir.path() / "plotdata" / "run1_parameter_estimates.dat"));

  tp.name = "overlay";
  tp.panels = false;
  tp.y_label = "estimate (SI)";
  tp.reference_lines = {{"truth", 12.0, ""}};
  WriteTelemetryPlot({{"mrac", &a}}, dir.path(), tp, PlotOptions{});
  ExpectImages(dir.path(), "overlay");
}

TEST(OutputPlots, BadInputIsRejectedBeforeGnuplotRuns) {
  TempDir dir;
  const sim::Log a = SyntheticRun(100, 1.0, 0.0);
  auto names = a.names();
  std::vector<std::vector<double>> cols;
  std::vector<std::string> kept;
  for (int c = 0; c < a.num_columns(); ++c) {
    if (names[c] == "err.pos") continue;
    kept.push_back(names[c]);
    cols.push_back(a.column(c));
  }
  const sim::Log no_epos = sim::Log::FromColumns(kept, cols);
  PlotOptions opt;
  std::string msg = ErrorOf([&] { WritePlots({{"good", &a}, {"broken", &no_epos}}, dir.path(), opt); });
  EXPECT_TRUE(Contains(msg, "'broken'")) << msg;
  EXPECT_TRUE(Contains(msg, "'err.pos'")) << msg;
  EXPECT_FALSE(fs::exists(dir.path() / "position_errors.gp"));  // nothing written

  const sim::Log empty = sim::Log::FromColumns({"t"}, {{}});
  EXPECT_TRUE(Contains(ErrorOf([&] { WritePlots({{"e", &empty}}, dir.path(), opt); }), "empty"));
  EXPECT_TRUE(Contains(ErrorOf([&] { WritePlots({{"n", nullptr}}, dir.path(), opt); }), "no log"));
  EXPECT_TRUE(Contains(ErrorOf([&] { WritePlots({}, dir.path(), opt); }), "no runs"));
  opt.max_points = 3;
  EXPECT_TRUE(Contains(ErrorOf([&] { WritePlots({{"a", &a}}, dir.path(), opt); }), "max_points"));

  TelemetryPlot tp;
  tp.name = "bad name";
  tp.columns = {"tel.theta_hat.0"};
  EXPECT_TRUE(Contains(ErrorOf([&] { WriteTelemetryPlot({{"a", &a}}, dir.path(), tp, PlotOptions{}); }),
                       "letters, digits"));
  tp.name = "est";
  tp.columns = {"tel.nope"};
  EXPECT_TRUE(Contains(ErrorOf([&] { WriteTelemetryPlot({{"a", &a}}, dir.path(), tp, PlotOptions{}); }),
                       "'tel.nope'"));
  tp.columns = {"tel.theta_hat.0"};
  tp.reference_lines = {{"x", 1.0, "tel.theta_hat.1"}};
  EXPECT_TRUE(Contains(ErrorOf([&] { WriteTelemetryPlot({{"a", &a}}, dir.path(), tp, PlotOptions{}); }),
                       "not plotted"));

  EXPECT_EQ(ParseFigure("control_inputs"), Figure::kControlInputs);
  EXPECT_TRUE(Contains(ErrorOf([] { ParseFigure("path"); }), "path3d, path_xy"));
}

TEST(OutputPlots, GnuplotFailureIsReportedWithItsOutput) {
  TempDir dir;
  const sim::Log a = SyntheticRun(100, 1.0, 0.0);
  PlotOptions opt;
  opt.figures = {Figure::kPositionErrors};
  opt.gnuplot = (dir.path() / "no-such-gnuplot").string();
  EXPECT_FALSE(GnuplotAvailable(opt.gnuplot));
  const std::string msg = ErrorOf([&] { WritePlots({{"a", &a}}, dir.path(), opt); });
  EXPECT_TRUE(Contains(msg, "gnuplot failed on " + (dir.path() / "position_errors.gp").string())) << msg;
  EXPECT_TRUE(Contains(msg, "exit status 127")) << msg;  // the shell's "command not found"
  EXPECT_TRUE(Contains(msg, "no-such-gnuplot")) << msg;  // ... and its message
}

TEST(OutputPlots, AFailureInAGroupedProcessNamesTheScriptThatFails) {
  // One gnuplot process draws several images; when it fails, the error is that of the script that
  // fails on its own (here a gnuplot wrapper refusing velocities.gp), not of the first in the group.
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (with pngcairo and svg) is not available";
  TempDir dir;
  const fs::path wrapper = dir.path() / "picky-gnuplot";
  {
    std::ofstream w(wrapper);
    w << "#!/bin/sh\nfor a in \"$@\"; do\n  if [ \"$a\" = velocities.gp ]; then echo 'velocities refused' >&2; exit 3; fi\n"
         "done\nexec gnuplot \"$@\"\n";
  }
  fs::permissions(wrapper, fs::perms::owner_all);
  const sim::Log a = SyntheticRun(500, 1.0, 0.0);
  PlotOptions opt;
  opt.gnuplot = wrapper.string();
  opt.plot_jobs = 1;  // every PNG in one process
  const fs::path out = dir.path() / "plots";
  const std::string msg = ErrorOf([&] { WritePlots({{"a", &a}}, out, opt); });
  EXPECT_TRUE(Contains(msg, "gnuplot failed on " + (out / "velocities.gp").string() + " (exit status 3)")) << msg;
  EXPECT_TRUE(Contains(msg, "velocities refused")) << msg;
}

}  // namespace
}  // namespace uvtrack::output
