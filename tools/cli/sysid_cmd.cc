// `tacsim sysid [--out DIR] [--set key=value ...] [--vehicle-model FILE] [--prbs]`: identifies the
// closed-loop setpoint->position model per axis from simulated step tests (src/sysid).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "controllers/registry.h"
#include "src/sysid/sysid_run.h"
#include "src/yaml/yaml_reader.h"
#include "src/common/interrupt.h"
#include "tools/cli/commands.h"

namespace tacsim::cli {

void AddSysidCommand(CLI::App& app) {
  struct Args {
    sysid::SysidRequest request;
    std::string out = "out/sysid";
    bool no_plot = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "sysid", "Identify X/Xd, Y/Yd from simulated step tests: DIR/model.yaml, sysid.json, plots");
  cmd->add_option("--out,-o", args->out, "output folder")->capture_default_str();
  cmd->add_option("--scenario", args->request.scenario_path,
                  "scenario with a sysid: section (default scenes/sysid.yaml)");
  cmd->add_option("--set", args->request.overrides,
                  "override a key: key.path=value, e.g. sysid.steps.hold_s=10 (repeatable)");
  cmd->add_option("--vehicle-model", args->request.vehicle_model_path,
                  "MJCF of the vehicle to identify (default: the scenario's)");
  cmd->add_flag("--prbs", args->request.prbs, "PRBS input instead of steps");
  cmd->add_flag("--no-plot", args->no_plot, "skip the gnuplot figures");
  cmd->callback([args] {
    LoadTactics(nullptr);
    InstallInterruptHandlers();
    const sysid::SysidSetup setup = sysid::LoadSysidSetup(args->request);
    if (!args->no_plot && !sysid::GnuplotAvailable()) {  // before a minute of flying, not after
      throw std::runtime_error("gnuplot not found on PATH: install gnuplot-nox (tools/deps.sh) "
                               "or pass --no-plot");
    }
    std::error_code ec;  // an unusable --out fails before a minute of flying, not after
    std::filesystem::create_directories(args->out, ec);
    if (ec) throw InputError("--out " + args->out + ": cannot create the output folder: " + ec.message());
    const sysid::SysidResult r = sysid::RunSysid(setup, MakeTactic);
    sysid::WriteSysidOutputs(r, args->out, !args->no_plot);
    for (const auto& a : r.axes) {
      const auto& id = a.id;
      std::fprintf(stderr, "%s: %s  fit %.2f %%%s\n", sysid::AxisName(a.records.axis),
                   id.has_thesis_form
                       ? (std::to_string(id.thesis_form.b) + " / (s^2 + " +
                          std::to_string(id.thesis_form.a1) + " s + " +
                          std::to_string(id.thesis_form.a0) + ")").c_str()
                       : "(no second-order all-pole form)",
                   id.fit_pct, id.poor_fit ? "  POOR FIT" : "");
    }
    std::fprintf(stderr, "%.1f s simulated in %.2f s -> %s\n", r.sim_time_s, r.wall_time_s,
                 args->out.c_str());
  });
}

}  // namespace tacsim::cli
