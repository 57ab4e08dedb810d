// Plug-in libraries for plugin_test.cc, one per FIXTURE_KIND (tests/CMakeLists.txt):
//   1 good: registers "fixture_hold", which holds the start position at the cruise altitude
//   2 duplicate: registers "hover", which the built-ins already have
//   3 other ABI: its entry point reports plug-in ABI 999
//   4 no entry point: a shared library that is not a tacsim plug-in
//   5 bad: a plug-in whose fault the environment variable TACSIM_FIXTURE_FAULT chooses, read at
//     each load: "null" (its entry point names no registration function), "throws" (its
//     registration throws), "twice" (it registers one name twice), or one field of the ABI
//     check that differs from the host's: "cxx_abi", "string_abi", "observation", "command",
//     "context", "message", "entry" (the sizes of the interface types)
// They use only what the headers define inline, so they load into any program.
#include "src/tactic/plugin.h"

#if FIXTURE_KIND == 1 || FIXTURE_KIND == 2
namespace {
class Hold : public tacsim::Tactic {
 public:
  explicit Hold(const Eigen::Vector3d& p) { sp_.position_m = p; }
  tacsim::Command Step(const tacsim::Observation&) override {
    tacsim::Command c;
    c.setpoint = sp_;
    c.mode = "hold";
    return c;
  }

 private:
  tacsim::PositionSetpoint sp_;
};

void Register(tacsim::TacticRegistrar& r) {
  r.Add({FIXTURE_KIND == 1 ? "fixture_hold" : "hover", "holds position_m",
         [](const tacsim::TacticContext& ctx, tacsim::YamlMap& params) -> std::unique_ptr<tacsim::Tactic> {
           // No parameters: YamlMap's readers live in the tacsim executable, which exports
           // them; a test program does not.
           Eigen::Vector3d p(ctx.initial_position_m.x(), ctx.initial_position_m.y(), ctx.cruise_altitude_m);
           return std::make_unique<Hold>(p);
         }});
}

}  // namespace
TACSIM_PLUGIN(Register)
#elif FIXTURE_KIND == 3
static void Register(tacsim::TacticRegistrar&) {}
extern "C" __attribute__((visibility("default"))) const tacsim::PluginInfo* tacsim_plugin_entry() {
  static tacsim::PluginInfo info = tacsim::ThisPluginAbi(&Register);
  info.abi_version = 999;
  return &info;
}
#elif FIXTURE_KIND == 5
#include <cstdlib>
#include <stdexcept>
#include <string>
namespace {
void Throws(tacsim::TacticRegistrar&) { throw std::runtime_error("the fixture refuses"); }
void Twice(tacsim::TacticRegistrar& r) {
  auto make = [](const tacsim::TacticContext&, tacsim::YamlMap&) -> std::unique_ptr<tacsim::Tactic> { return nullptr; };
  r.Add({"fixture_twice", "first", make});
  r.Add({"fixture_twice", "second", make});
}
}  // namespace
extern "C" __attribute__((visibility("default"))) const tacsim::PluginInfo* tacsim_plugin_entry() {
  const char* env = std::getenv("TACSIM_FIXTURE_FAULT");
  const std::string fault = env ? env : "";
  static tacsim::PluginInfo info;
  info = tacsim::ThisPluginAbi(fault == "throws" ? &Throws : &Twice);
  if (fault == "null") info.register_tactics = nullptr;
  if (fault == "cxx_abi") info.cxx_abi += 1;
  if (fault == "string_abi") info.cxx11_string_abi = 1 - info.cxx11_string_abi;
  if (fault == "observation") info.sizeof_observation += 8;
  if (fault == "command") info.sizeof_command += 8;
  if (fault == "context") info.sizeof_context += 8;
  if (fault == "message") info.sizeof_message += 8;
  if (fault == "entry") info.sizeof_entry += 8;
  return &info;
}
#else
extern "C" __attribute__((visibility("default"))) int not_a_tacsim_plugin() { return 4; }
#endif
