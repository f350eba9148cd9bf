#include "fuzz_entries.hpp"

#include <cxxabi.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <typeinfo>
#include <vector>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/text_file.hpp"
#include "uvtrack/output/csv.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::fuzz {

namespace fs = std::filesystem;

namespace {

std::string Text(const std::uint8_t* data, std::size_t size) {
  return size == 0 ? std::string() : std::string(reinterpret_cast<const char*>(data), size);
}

/// The shipped scenarios/ folder (first data directory that has default.yaml).
const fs::path& ScenariosDir() {
  static const fs::path dir = [] {
    for (const auto& d : scenario::DataSearchPath()) {
      std::error_code ec;
      if (fs::is_regular_file(d / "scenarios" / "default.yaml", ec)) return d / "scenarios";
    }
    std::fprintf(stderr, "fuzz: no data directory with scenarios/default.yaml (set UVTRACK_DATA_DIR)\n");
    std::abort();
  }();
  return dir;
}

/// Loads and builds, then touches what the CLI uses of a loaded scenario.
void Exercise(const std::string& text, const std::vector<std::string>& sets) {
  const scenario::Scenario s = scenario::Scenario::FromText(text, "fuzz.yaml", ScenariosDir(), sets);
  for (std::size_t i = 0; i < s.num_controllers() && i < 2; ++i) (void)s.Build(i);
  (void)s.ResolvedYaml();
  (void)s.EffectSummary();
}

}  // namespace

void ScenarioEntry(const std::uint8_t* data, std::size_t size) {
  try {
    Exercise(Text(data, size), {});
  } catch (const Error&) {
  }
}

void VehicleEntry(const std::uint8_t* data, std::size_t size) {
  try {
    const scenario::VehicleInfo v = scenario::LoadVehicleFromText(Text(data, size), "fuzz_vehicle.yaml");
    (void)v;
  } catch (const Error&) {
  }
}

void SetOverrideEntry(const std::uint8_t* data, std::size_t size) {
  static const std::string base = ReadTextFile(ScenariosDir() / "default.yaml", "scenario file");
  const std::string text = Text(data, size);
  std::vector<std::string> sets;
  std::size_t pos = 0;
  while (pos <= text.size() && sets.size() < kMaxSetLines) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    sets.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  try {
    Exercise(base, sets);
  } catch (const Error&) {
  }
}

void LogCsvEntry(const std::uint8_t* data, std::size_t size) {
  try {
    const sim::Log log = output::ParseLogCsv(Text(data, size), "fuzz_log.csv");
    (void)log;
  } catch (const Error&) {
  }
}

std::span<const Harness> Harnesses() {
  static constexpr std::array<Harness, 4> kHarnesses = {{
      {"scenario", &ScenarioEntry},
      {"vehicle", &VehicleEntry},
      {"set_override", &SetOverrideEntry},
      {"log_csv", &LogCsvEntry},
  }};
  return kHarnesses;
}

int RunFuzzInput(Entry entry, const std::uint8_t* data, std::size_t size) {
  try {
    entry(data, size);
  } catch (const std::exception& e) {
    int status = 0;
    char* type = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
    std::fprintf(stderr, "fuzz finding: uncaught %s (not a uvtrack::Error): %s\n", status == 0 ? type : typeid(e).name(),
                 e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz finding: uncaught exception that is not a std::exception\n");
    std::abort();
  }
  return 0;
}

}  // namespace uvtrack::fuzz
