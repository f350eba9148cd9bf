// libFuzzer target "scenario": uvtrack::fuzz::ScenarioEntry (fuzz_entries.hpp, docs/fuzzing.md).
#include <cstddef>
#include <cstdint>

#include "fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return uvtrack::fuzz::RunFuzzInput(&uvtrack::fuzz::ScenarioEntry, data, size);
}
