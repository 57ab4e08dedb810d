// The built-in tactics. They register into the core's registry (src/tactic/registry.h), where
// plug-in libraries register theirs too; every built-in is listed explicitly in registry.cc.
#ifndef TACSIM_CONTROLLERS_REGISTRY_H_
#define TACSIM_CONTROLLERS_REGISTRY_H_

#include <memory>
#include <string>
#include <vector>

#include "src/yaml/yaml_reader.h"
#include "src/tactic/registry.h"

namespace tacsim {

// Registers the built-in tactics into the core registry; only the first call registers.
void RegisterBuiltinTactics();

// Every registered tactic (built-ins first, then those of loaded plug-ins). These register the
// built-ins first if that has not happened yet.

// A tactic's parameters as its factory reads them (name, kind, unit, default, range), found by
// building it from each of its examples under a KeyRecorder; paths relative to the params map.
struct TacticSchema {
  std::vector<KeyRecord> params;  // one per key path, in first-read order
};
// The context DescribeTactic builds tactics in: vehicle 1 of a team of 3, the default plant.
TacticContext DescribeContext();
// Throws InputError if an example does not build (a registry bug, caught by the tests).
TacticSchema DescribeTactic(const TacticEntry& entry);
// The examples of `entry` ("{}" when it has none).
std::vector<std::string> TacticExamples(const TacticEntry& entry);

const std::vector<TacticEntry>& TacticRegistry();
std::vector<std::string> TacticNames();
// Builds a tactic; unknown names get an InputError naming the closest registered one.
std::unique_ptr<Tactic> MakeTactic(const std::string& name, const TacticContext& ctx,
                                   YamlMap& params);

}  // namespace tacsim

#endif  // TACSIM_CONTROLLERS_REGISTRY_H_
