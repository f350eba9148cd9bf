#include "cli_common.hpp"

#include "uvtrack/common/error.hpp"

namespace uvtrack::cli {

std::size_t ControllerIndex(const scenario::Scenario& s, const std::string& name, const std::string& scenario_file) {
  if (name.empty()) return 0;
  std::string names;
  for (std::size_t i = 0; i < s.num_controllers(); ++i) {
    if (s.controller_name(i) == name) return i;
    names += (i ? ", " : "") + s.controller_name(i);
  }
  throw Error("--controller " + name + ": no such controller in " + scenario_file + " (it has: " + names + ")");
}

}  // namespace uvtrack::cli
