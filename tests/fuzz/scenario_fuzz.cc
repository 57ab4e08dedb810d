// libFuzzer target for what a scenario goes through before the first physics step, plug-in free:
// arbitrary bytes -> LoadYamlString -> --set overrides -> ParseScenario -> every vehicle's tactic
// built from its parameters by the built-in registry (the factories' parameter readers, then
// YamlMap::Finish's unknown-key check) -> ComposeScene (the MJCF text of the team). The only
// acceptable failure is tacsim::InputError; any other exception, crash, hang or sanitizer report
// is a bug. Built with -DTACSIM_FUZZ=ON (clang only), run by tools/fuzz.sh on a seed corpus of
// scenes/**/*.yaml.
//
// Input format: the YAML text; each of its first lines that starts with "#set " (up to 4) has the
// rest of the line applied as a --set override, in order (so the fuzzer explores ApplyOverride's
// key paths and values too). MuJoCo does not compile the composed scene here (a millisecond per
// input; the compose step's own checks run).
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "controllers/registry.h"
#include "src/io/scenario.h"
#include "src/sim/compose.h"
#include "src/vehicle/plant_model.h"
#include "src/yaml/yaml_reader.h"

namespace {

// Plant model files are read once (the same few files for every input).
const tacsim::PlantModel& Plant(const std::string& path) {
  static std::map<std::string, tacsim::PlantModel> plants;
  auto it = plants.find(path);
  if (it == plants.end()) it = plants.emplace(path, tacsim::LoadPlantModel(path)).first;
  return it->second;
}

// Builds every vehicle's tactic as the runner does (src/sim/simulation.cc, Build).
void BuildTactics(const tacsim::Scenario& s) {
  const int n = static_cast<int>(s.vehicles.size());
  for (int i = 0; i < n && i < 16; ++i) {
    const tacsim::VehicleConfig& cfg = s.vehicles[i];
    tacsim::TacticContext ctx;
    ctx.self_index = i;
    ctx.team_size = n;
    ctx.vehicle_name = cfg.name;
    ctx.initial_position_m = cfg.position_m;
    ctx.period_s = s.rates.tactic_period_s;
    ctx.inner_period_s = 1.0 / s.rates.low_level_hz;
    ctx.cruise_altitude_m = s.cruise_altitude_m;
    ctx.plant = Plant(cfg.plant_model_path);
    tacsim::YamlMap params = cfg.tactic_params.IsDefined() && !cfg.tactic_params.IsNull()
                                 ? tacsim::YamlMap(cfg.tactic_params, cfg.params_where, cfg.params_path)
                                 : tacsim::YamlMap::Empty(cfg.params_where, "vehicles." + std::to_string(i) + ".tactic.params");
    auto tactic = tacsim::MakeTactic(cfg.tactic, ctx, params);
    params.Finish();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A fixed name in the source tree, so relative paths (worlds/, models/) resolve as for scenes/.
  const std::string name = std::string(TACSIM_SOURCE_DIR) + "/scenes/fuzz.yaml";
  try {
    YAML::Node root = tacsim::LoadYamlString(text, name);
    size_t line = 0;
    for (int k = 0; k < 4 && text.compare(line, 5, "#set ") == 0; ++k) {
      const size_t end = text.find('\n', line);
      tacsim::ApplyOverride(root, text.substr(line + 5, end == std::string::npos ? std::string::npos : end - line - 5));
      if (end == std::string::npos) break;
      line = end + 1;
    }
    const tacsim::Scenario s = tacsim::ParseScenario(root, name);
    BuildTactics(s);
    (void)tacsim::ComposeScene(s, tacsim::SceneUse::kPhysics);
  } catch (const tacsim::InputError&) {
    // Expected for bad input.
  }
  return 0;
}
