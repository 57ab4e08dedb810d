// The tactic registry of a CLI run: built-ins, --plugin libraries, the scenario's plug-ins.
#include "controllers/registry.h"
#include "src/io/scenario.h"
#include "src/tactic/plugin.h"
#include "tools/cli/commands.h"

namespace tacsim::cli {

std::vector<std::string>& PluginPaths() {
  static std::vector<std::string> paths;
  return paths;
}

void LoadTactics(const Scenario* scenario) {
  RegisterBuiltinTactics();
  for (const auto& p : PluginPaths()) LoadTacticPlugin(p, "--plugin");
  if (scenario) {
    for (const auto& p : scenario->plugins) LoadTacticPlugin(p, scenario->plugins_where.ToString());
  }
}

}  // namespace tacsim::cli
