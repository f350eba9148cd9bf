// Loading scenario texts in tests and reading the error they are refused with.
#pragma once

#include <string>
#include <vector>

namespace uvtrack::testing {

/// The uvtrack::Error message with which scenario::Scenario::FromText refuses `text` (loaded as
/// "test.yaml" from the working folder, with the --set style overrides `sets`), or "" when it loads.
std::string ScenarioLoadError(const std::string& text, const std::vector<std::string>& sets = {});

}  // namespace uvtrack::testing
