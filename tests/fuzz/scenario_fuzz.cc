// libFuzzer target for the scenario loader: arbitrary bytes -> LoadYamlString -> (optional
// --set override) -> ParseScenario. The only acceptable failure is tacsim::InputError; any other
// exception, crash, hang or sanitizer report is a bug. Built with -DTACSIM_FUZZ=ON (clang only),
// run by tools/fuzz.sh on a seed corpus of scenes/*.yaml.
//
// Input format: the YAML text; if its first line starts with "#set ", the rest of that line is
// applied as a --set override first (so the fuzzer explores ApplyOverride too).
#include <cstddef>
#include <cstdint>
#include <string>

#include "src/io/scenario.h"
#include "src/yaml/yaml_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A fixed name in the source tree, so relative paths (worlds/, models/) resolve as for scenes/.
  const std::string name = std::string(TACSIM_SOURCE_DIR) + "/scenes/fuzz.yaml";
  try {
    YAML::Node root = tacsim::LoadYamlString(text, name);
    if (text.rfind("#set ", 0) == 0) {
      tacsim::ApplyOverride(root, text.substr(5, text.find('\n') == std::string::npos ? std::string::npos
                                                                                       : text.find('\n') - 5));
    }
    const tacsim::Scenario s = tacsim::ParseScenario(root, name);
    (void)s;
  } catch (const tacsim::InputError&) {
    // Expected for bad input.
  }
  return 0;
}
