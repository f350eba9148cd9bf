// Helpers shared by the CLI's commands.
#pragma once

#include <cstddef>
#include <string>

#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::cli {

/// Index of the controller called `name` in `s` (0 when name is empty: the first). Throws
/// uvtrack::Error (exit 2) naming the scenario file and the controllers it has.
std::size_t ControllerIndex(const scenario::Scenario& s, const std::string& name, const std::string& scenario_file);

}  // namespace uvtrack::cli
