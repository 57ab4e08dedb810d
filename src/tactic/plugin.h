// Tactic plug-ins: shared libraries loaded at run time that register tactics into the core
// registry (src/tactic/registry.h), so a tactic can be flown without rebuilding tacsim.
//
// A plug-in defines its registration function and exports it with TACSIM_PLUGIN, the one entry
// point tacsim looks up:
//
//   #include "src/tactic/plugin.h"
//   void Register(tacsim::TacticRegistrar& r) {
//     r.Add({"my_tactic", "what it does", MakeMyTactic});
//   }
//   TACSIM_PLUGIN(Register)
//
// The loader (like MuJoCo's mj_loadPluginLibrary: dlopen, then registration into one global
// table whose names are unique; libraries are never unloaded, their code stays referenced by the
// tactics they made) checks, before calling into the library:
//   - the file loads (every symbol it needs resolves: RTLD_NOW);
//   - it exports the entry point `tacsim_plugin_entry`;
//   - it was compiled against the same plug-in ABI: TACSIM_PLUGIN_ABI_VERSION, the C++ ABI
//     of the compiler, and the sizes of the interface types (a changed interface that forgot to
//     bump the version is still caught);
//   - none of its tactic names is registered already.
// Each failure is an InputError (exit 2) naming the file. Core symbols (YamlMap, InputError,
// LinearMpc, ...) resolve against the tacsim executable, which exports them.
#ifndef TACSIM_SRC_TACTIC_PLUGIN_H_
#define TACSIM_SRC_TACTIC_PLUGIN_H_

#include <cstddef>
#include <string>

#include "src/tactic/registry.h"
#include "src/tactic/tactic.h"

// Bump on every change of src/tactic/tactic.h, src/tactic/registry.h or this file that changes
// what a plug-in compiled against them expects.
// 2: Tactic::PredictedPath (a new virtual); 3: InputError holds its location (a plug-in throws it).
#define TACSIM_PLUGIN_ABI_VERSION 3

namespace tacsim {

// What the entry point returns. Plain C layout: it is read before anything else is trusted.
struct PluginInfo {
  int abi_version;          // TACSIM_PLUGIN_ABI_VERSION of the plug-in's headers
  int cxx_abi;              // __GXX_ABI_VERSION (or 0)
  int cxx11_string_abi;     // _GLIBCXX_USE_CXX11_ABI (or -1)
  size_t sizeof_observation, sizeof_command, sizeof_context, sizeof_message, sizeof_entry;
  void (*register_tactics)(TacticRegistrar& registrar);
};

// The values of this build, which a plug-in's PluginInfo must match.
inline PluginInfo ThisPluginAbi(void (*register_tactics)(TacticRegistrar&)) {
  return PluginInfo{TACSIM_PLUGIN_ABI_VERSION,
#ifdef __GXX_ABI_VERSION
                    __GXX_ABI_VERSION,
#else
                    0,
#endif
#ifdef _GLIBCXX_USE_CXX11_ABI
                    _GLIBCXX_USE_CXX11_ABI,
#else
                    -1,
#endif
                    sizeof(Observation), sizeof(Command), sizeof(TacticContext), sizeof(Message),
                    sizeof(TacticEntry), register_tactics};
}

// Loads one plug-in library and registers its tactics. `where` names what asked for it (a
// scenario key, "--plugin") in messages. Loading the same file twice registers it once.
// Throws InputError on every failure listed above.
void LoadTacticPlugin(const std::string& path, const std::string& where);

}  // namespace tacsim

// The name of the one exported entry point.
#define TACSIM_PLUGIN_ENTRY_NAME "tacsim_plugin_entry"

// Defines the entry point: extern "C" const tacsim::PluginInfo* tacsim_plugin_entry().
#define TACSIM_PLUGIN(register_function)                                                \
  extern "C" __attribute__((visibility("default"))) const ::tacsim::PluginInfo*         \
  tacsim_plugin_entry() {                                                                \
    static const ::tacsim::PluginInfo info = ::tacsim::ThisPluginAbi(&(register_function)); \
    return &info;                                                                        \
  }

#endif  // TACSIM_SRC_TACTIC_PLUGIN_H_
