#include "scenario_errors.hpp"

#include "uvtrack/common/error.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::testing {

std::string ScenarioLoadError(const std::string& text, const std::vector<std::string>& sets) {
  try {
    scenario::Scenario::FromText(text, "test.yaml", ".", sets);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace uvtrack::testing
