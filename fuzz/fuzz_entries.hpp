// The entry functions of the fuzz harnesses (docs/fuzzing.md), shared by the libFuzzer targets in
// fuzz/ and by the regression test tests/unit/fuzz_regression_test.cpp, so that a saved input is
// replayed through exactly the code the fuzzer ran.
//
// Each entry feeds one input to one loader. It returns normally when the loader accepted the input
// or refused it with uvtrack::Error (or a subclass): both are correct outcomes. Every other
// exception propagates (the harness aborts with its type and message, the test fails); a crash,
// a sanitizer report, a hang or an exhausted memory limit is a finding by itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace uvtrack::fuzz {

using Entry = void (*)(const std::uint8_t* data, std::size_t size);

/// A scenario file's text: Scenario::FromText (parse, validate, build every component), then
/// Build of the first controllers, ResolvedYaml and EffectSummary. Relative vehicle paths resolve
/// against the shipped scenarios/ folder.
void ScenarioEntry(const std::uint8_t* data, std::size_t size);
/// A vehicle file's text: scenario::LoadVehicleFromText (parse, validate, default actuation).
void VehicleEntry(const std::uint8_t* data, std::size_t size);
/// `--set` overrides, one per line (at most kMaxSetLines), applied to the shipped
/// scenarios/default.yaml through Scenario::FromText, as `uvtrack validate --set ...` does.
void SetOverrideEntry(const std::uint8_t* data, std::size_t size);
/// A log.csv file's text: output::ParseLogCsv.
void LogCsvEntry(const std::uint8_t* data, std::size_t size);

inline constexpr std::size_t kMaxSetLines = 16;

struct Harness {
  std::string_view name;  ///< the harness (fuzz/<name>_fuzzer.cpp, tests/fuzz_regressions/<name>/)
  Entry entry;
};
/// Every harness: scenario, vehicle, set_override, log_csv.
std::span<const Harness> Harnesses();

/// LLVMFuzzerTestOneInput's body: runs `entry`; an exception that is not a uvtrack::Error is
/// printed with its type and message and aborts (so libFuzzer saves the input as a crash).
int RunFuzzInput(Entry entry, const std::uint8_t* data, std::size_t size);

}  // namespace uvtrack::fuzz
