// Streamed outputs (a long run's log written in chunks, issue 14 item 5): log.csv written
// incrementally equals the one-shot file byte for byte; the streaming plot thinner keeps short
// logs whole and long ones within max_points, with real path points and ThinEnvelope's extremes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "uvtrack/common/error.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/output/plot_thinning.hpp"
#include "uvtrack/output/plots.hpp"
#include "uvtrack/sim/log.hpp"

namespace uvtrack::output {
namespace {

namespace fs = std::filesystem;

fs::path TempFile(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return fs::temp_directory_path() /
         ("uvtrack_streaming_" + std::string(info->name()) + "_" + std::to_string(::getpid()) + "_" + name);
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

sim::Log Rows(const sim::Log& log, std::size_t begin, std::size_t end) {
  std::vector<std::vector<double>> cols;
  for (int c = 0; c < log.num_columns(); ++c) {
    const auto& v = log.column(c);
    cols.emplace_back(v.begin() + static_cast<std::ptrdiff_t>(begin), v.begin() + static_cast<std::ptrdiff_t>(end));
  }
  return sim::Log::FromColumns(log.names(), std::move(cols));
}

/// A path-and-signal log of n rows: t, x, y, z (a helix), ref.x, u (chattering), err.pos.
sim::Log HelixLog(std::size_t n) {
  std::vector<std::string> names{"t", "x", "y", "z", "ref.x", "u", "err.pos"};
  std::vector<std::vector<double>> cols(names.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    cols[0].push_back(t);
    cols[1].push_back(std::cos(t));
    cols[2].push_back(std::sin(t));
    cols[3].push_back(0.1 * t);
    cols[4].push_back(std::cos(t) + 0.5);
    cols[5].push_back((k % 2 ? 1.0 : -1.0) + 0.001 * static_cast<double>(k));
    cols[6].push_back(k == n / 3 ? std::numeric_limits<double>::quiet_NaN() : std::exp(-t));
  }
  return sim::Log::FromColumns(std::move(names), std::move(cols));
}

TEST(StreamingCsv, ChunkedWritesEqualTheOneShotFile) {
  const sim::Log log = HelixLog(5003);
  const fs::path whole = TempFile("whole.csv"), chunked = TempFile("chunked.csv");
  WriteLogCsv(log, whole);
  {
    LogCsvWriter w(log, chunked);
    for (std::size_t b = 0; b < log.rows(); b += 999) w.Append(Rows(log, b, std::min(b + 999, log.rows())));
    w.Close();
    EXPECT_EQ(w.bytes_written(), fs::file_size(chunked));
  }
  EXPECT_EQ(ReadFile(chunked), ReadFile(whole));
  // A header-only file (a run that logged no row).
  {
    LogCsvWriter w(Rows(log, 0, 0), chunked);
    w.Close();
  }
  EXPECT_EQ(ReadFile(chunked), "t,x,y,z,ref.x,u,err.pos\n");
  fs::remove(whole);
  fs::remove(chunked);
}

TEST(StreamingCsv, AFullDiskIsAWriteError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const sim::Log log = HelixLog(100000);
  LogCsvWriter w(log, "/dev/full");
  EXPECT_THROW(
      {
        w.Append(log);
        w.Close();
      },
      WriteError);
}

TEST(StreamingPlotThinner, ShortLogsAreKeptWhole) {
  const sim::Log log = HelixLog(900);
  StreamingPlotThinner thin(log.rows() + 2, 1000);
  for (std::size_t b = 0; b < log.rows(); b += 100) thin.Add(Rows(log, b, std::min(b + 100, log.rows())));
  const sim::Log out = thin.Finish();
  ASSERT_EQ(out.names(), log.names());
  for (int c = 0; c < log.num_columns(); ++c) {
    const auto &a = out.column(c), &b = log.column(c);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (std::isnan(b[k])) {
        EXPECT_TRUE(std::isnan(a[k]));
      } else {
        EXPECT_EQ(a[k], b[k]) << log.names()[static_cast<std::size_t>(c)] << " row " << k;
      }
    }
  }
}

TEST(StreamingPlotThinner, LongLogsFitMaxPointsWithRealPathPointsAndEnvelopes) {
  const std::size_t n = 100001, max_points = 1000;
  const sim::Log log = HelixLog(n);
  StreamingPlotThinner thin(n, max_points);
  for (std::size_t b = 0; b < n; b += 4096) thin.Add(Rows(log, b, std::min(b + 4096, n)));
  const sim::Log out = thin.Finish();
  EXPECT_LE(out.rows(), max_points);
  EXPECT_GT(out.rows(), max_points * 9 / 10);
  // Same buckets as ThinEnvelope over the whole log: identical time series columns.
  const sim::Log env = ThinEnvelope(log, {"u", "err.pos"}, max_points);
  EXPECT_EQ(out.column("t"), env.column("t"));
  EXPECT_EQ(out.column("u"), env.column("u"));
  const auto &e1 = out.column("err.pos"), &e2 = env.column("err.pos");
  ASSERT_EQ(e1.size(), e2.size());
  int nan_rows = 0;
  for (std::size_t k = 0; k < e1.size(); ++k) {
    if (std::isnan(e2[k])) {
      ++nan_rows;
      EXPECT_TRUE(std::isnan(e1[k]));
    } else {
      EXPECT_EQ(e1[k], e2[k]);
    }
  }
  EXPECT_EQ(nan_rows, 2);  // the bucket holding the NaN
  // Path columns: every thinned row is a real row of the log (x, y, z, ref.x from one time).
  const auto& t = out.column("t");
  for (std::size_t k = 0; k < out.rows(); ++k) {
    const auto row = static_cast<std::size_t>(std::lround(t[k] / 0.01));
    EXPECT_EQ(out.column("x")[k], log.column("x")[row]);
    EXPECT_EQ(out.column("y")[k], log.column("y")[row]);
    EXPECT_EQ(out.column("z")[k], log.column("z")[row]);
    EXPECT_EQ(out.column("ref.x")[k], log.column("ref.x")[row]);
  }
  EXPECT_EQ(out.column("t").back(), log.column("t").back());  // the last row is kept
  // WritePlots' own thinning leaves a log of this size untouched.
  EXPECT_EQ(ThinEnvelope(out, {"u"}, max_points).column("u"), out.column("u"));
  EXPECT_THROW(StreamingPlotThinner(10, 3), Error);
}

}  // namespace
}  // namespace uvtrack::output
