// Replays every input saved under tests/fuzz_regressions/<harness>/ (docs/fuzzing.md) through the
// entry function its libFuzzer harness runs (fuzz/fuzz_entries.hpp). Each file is an input that
// once crashed a harness, tripped a sanitizer or escaped with an exception that is not a
// uvtrack::Error; it must now be accepted or refused with a uvtrack::Error. On the old bug the
// test fails: the escaping exception fails the expectation, a crash or an abort ends the test
// binary (and so fails this test under ctest), a sanitizer build reports the memory error.
//
// Also: the text entry points the harnesses use agree with the file loaders they stand for.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "fuzz_entries.hpp"
#include "uvtrack/common/error.hpp"
#include "uvtrack/common/text_file.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace {

namespace fs = std::filesystem;
using uvtrack::fuzz::Harnesses;

const fs::path kRegressions = fs::path(UVTRACK_SOURCE_DIR) / "tests" / "fuzz_regressions";

std::vector<fs::path> FilesOf(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(FuzzRegressions, EveryFolderNamesAHarness) {
  std::set<std::string> names;
  for (const auto& h : Harnesses()) names.insert(std::string(h.name));
  std::error_code ec;
  if (!fs::is_directory(kRegressions, ec)) GTEST_SKIP() << "no " << kRegressions << " yet";
  for (const auto& e : fs::directory_iterator(kRegressions)) {
    if (!e.is_directory()) continue;
    EXPECT_TRUE(names.count(e.path().filename().string()))
        << e.path() << " is not the name of a harness (fuzz/fuzz_entries.cpp Harnesses())";
  }
}

TEST(FuzzRegressions, SavedInputsAreAcceptedOrRefusedWithUvtrackError) {
  int replayed = 0;
  for (const auto& h : Harnesses()) {
    for (const auto& file : FilesOf(kRegressions / std::string(h.name))) {
      SCOPED_TRACE(file.string());
      const std::string data = Bytes(file);
      EXPECT_NO_THROW(h.entry(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()));
      ++replayed;
    }
  }
  RecordProperty("replayed", replayed);
}

// The entries take every input, also the empty one.
TEST(FuzzRegressions, EntriesTakeTheEmptyInput) {
  for (const auto& h : Harnesses()) {
    SCOPED_TRACE(std::string(h.name));
    EXPECT_NO_THROW(h.entry(nullptr, 0));
  }
}

// ---- the text entry points stand for the file loaders ----

TEST(FuzzEntryPoints, LoadVehicleFromTextEqualsLoadVehicle) {
  for (const std::string& name : uvtrack::scenario::ListVehicles()) {
    SCOPED_TRACE(name);
    const auto from_file = uvtrack::scenario::LoadVehicle(name);
    const auto from_text =
        uvtrack::scenario::LoadVehicleFromText(uvtrack::ReadTextFile(from_file.file, "YAML file"), from_file.file, name);
    EXPECT_EQ(from_text.name, from_file.name);
    EXPECT_EQ(from_text.file, from_file.file);
    EXPECT_EQ(from_text.resolved_yaml, from_file.resolved_yaml);
  }
}

TEST(FuzzEntryPoints, LoadVehicleFromTextChecksTheExpectedName) {
  const auto v = uvtrack::scenario::LoadVehicle("remus100");
  const std::string text = uvtrack::ReadTextFile(v.file, "YAML file");
  EXPECT_NO_THROW(uvtrack::scenario::LoadVehicleFromText(text, "x.yaml"));
  try {
    uvtrack::scenario::LoadVehicleFromText(text, "other.yaml", "other");
    FAIL() << "the name mismatch was not refused";
  } catch (const uvtrack::Error& e) {
    EXPECT_NE(std::string(e.what()).find("other.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not match the file name 'other'"), std::string::npos) << e.what();
  }
}

TEST(FuzzEntryPoints, ParseLogCsvEqualsReadLogCsvAndNamesTheLabel) {
  const fs::path dir = fs::temp_directory_path() / ("uvtrack_fuzz_entry_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto log = uvtrack::sim::Log::FromColumns({"t", "\"q\",x"}, {{0.0, 0.5}, {1e300, -0.0}});
  uvtrack::output::WriteLogCsv(log, dir / "log.csv");
  const auto a = uvtrack::output::ReadLogCsv(dir / "log.csv");
  const auto b = uvtrack::output::ParseLogCsv(uvtrack::ReadTextFile(dir / "log.csv", "log"), "label.csv");
  fs::remove_all(dir);
  EXPECT_EQ(a.names(), b.names());
  ASSERT_EQ(b.rows(), 2u);
  for (int c = 0; c < b.num_columns(); ++c) EXPECT_EQ(a.column(c), b.column(c));
  try {
    uvtrack::output::ParseLogCsv("t,v\n1,2\n\n", "label.csv");
    FAIL() << "a blank line was accepted";
  } catch (const uvtrack::Error& e) {
    EXPECT_EQ(std::string(e.what()), "label.csv:3: blank line");
  }
}

// ---- the findings' messages: located uvtrack::Errors ----

std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    (void)uvtrack::scenario::Scenario::FromText(text, "in.yaml", fs::path(UVTRACK_SOURCE_DIR) / "scenarios", sets);
  } catch (const uvtrack::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FuzzFindings, AStrayCommaIsALocatedSyntaxError) {
  EXPECT_EQ(ErrorOf("# a comment\n,\n"),
            "in.yaml:2:1: YAML syntax error: unexpected token here (a stray ',' outside [ ] or { }?)");
  EXPECT_EQ(ErrorOf("[a, b]\n,\n"),
            "in.yaml:2:1: YAML syntax error: unexpected token here (a stray ',' outside [ ] or { }?)");
  // A second document is still named as such, at its first node.
  EXPECT_NE(ErrorOf("name: a\n---\nname: b\n").find("in.yaml:3:1: a second YAML document"), std::string::npos);
}

TEST(FuzzFindings, AVehicleNameTooLongForTheFileSystemIsALocatedError) {
  const std::string base = uvtrack::ReadTextFile(fs::path(UVTRACK_SOURCE_DIR) / "scenarios" / "default.yaml", "s");
  const std::string long_name(300, 'a');
  const auto line_of_vehicle = [&] {
    const auto pos = base.find("\nvehicle: ");
    return std::to_string(std::count(base.begin(), base.begin() + static_cast<long>(pos) + 1, '\n') + 1);
  }();
  for (const std::string& v : {long_name, long_name + ".yaml", "/" + long_name + ".yaml"}) {
    SCOPED_TRACE(v);
    std::string text = base;
    text.replace(text.find("vehicle: bluerov2_heavy"), 23, "vehicle: " + v);
    const std::string e = ErrorOf(text);
    EXPECT_EQ(e.rfind("in.yaml:" + line_of_vehicle + ":", 0), 0u) << e;
    EXPECT_NE(e.find("cannot be looked up: File name too long"), std::string::npos) << e;
  }
  const std::string e = ErrorOf(base, {"actuation_file=" + long_name});
  EXPECT_NE(e.find("actuation_file: actuation file"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot be looked up: File name too long"), std::string::npos) << e;
}

}  // namespace
