// Tactic plug-ins: loading and its errors (fixture libraries of fixture_plugin.cc), the CLI's
// exit code 2, and an out-of-tree tactic built against an install of this build tree and flown
// through the installed binary.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "controllers/registry.h"
#include "src/io/log_table.h"
#include "src/tactic/plugin.h"

namespace tacsim {
namespace {
namespace fs = std::filesystem;

std::string Fixture(const char* name) { return std::string(TACSIM_FIXTURE_DIR) + "/" + name + ".so"; }

std::string LoadError(const std::string& path) {
  try {
    LoadTacticPlugin(path, "test");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct Shell {
  int exit_code = -1;
  std::string output;
};

Shell Sh(const std::string& cmd) {
  Shell r;
  std::FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = fs::temp_directory_path() / (tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& s) const { return (path_ / s).string(); }

 private:
  fs::path path_;
};

TEST(PluginLoad, RegistersItsTacticsWithTheirOrigin) {
  RegisterBuiltinTactics();
  const std::string path = Fixture("fixture_good");
  ASSERT_EQ(LoadError(path), "");
  const std::string origin = TacticOrigin("fixture_hold");
  EXPECT_EQ(fs::path(origin), fs::canonical(path));
  EXPECT_EQ(TacticOrigin("hover"), "built-in");
  TacticContext ctx;
  ctx.initial_position_m = {1.0, 2.0, 0.0};
  ctx.cruise_altitude_m = 0.7;
  YamlMap params = YamlMap::Empty("test", "params");
  auto t = MakeTactic("fixture_hold", ctx, params);
  const Command c = t->Step(Observation{});
  EXPECT_EQ(c.setpoint.position_m, Eigen::Vector3d(1.0, 2.0, 0.7));
  EXPECT_EQ(c.mode, "hold");
  // A second load of the same file (another path to it, too) registers nothing again.
  const size_t n = TacticRegistry().size();
  EXPECT_EQ(LoadError(fs::path(path).parent_path().string() + "/./fixture_good.so"), "");
  EXPECT_EQ(TacticRegistry().size(), n);
}

TEST(PluginLoad, DuplicateNameIsAnInputErrorNamingBothOrigins) {
  RegisterBuiltinTactics();
  const size_t n = TacticRegistry().size();
  const std::string e = LoadError(Fixture("fixture_duplicate"));
  EXPECT_NE(e.find("fixture_duplicate.so"), std::string::npos) << e;
  EXPECT_NE(e.find("tactic 'hover' is already registered by built-in"), std::string::npos) << e;
  EXPECT_EQ(TacticRegistry().size(), n);  // nothing of it registered
}

TEST(PluginLoad, OtherAbiIsAnInputError) {
  const std::string e = LoadError(Fixture("fixture_abi"));
  EXPECT_NE(e.find("built for another tacsim: plug-in ABI 999"), std::string::npos) << e;
  EXPECT_NE(e.find("this tacsim has plug-in ABI " + std::to_string(TACSIM_PLUGIN_ABI_VERSION)),
            std::string::npos) << e;
}

TEST(PluginLoad, MissingEntryPointIsAnInputError) {
  const std::string e = LoadError(Fixture("fixture_noentry"));
  EXPECT_NE(e.find("no exported symbol 'tacsim_plugin_entry'"), std::string::npos) << e;
}

// The loader's other refusals, each from a library that is a plug-in in every other respect: a
// null registration function, a registration that throws, one name registered twice, and every
// field of the ABI check (the C++ ABI, the string ABI, the size of each interface type). Each is
// an InputError naming the file, and nothing of the library is registered.
std::string LoadBad(const std::string& fault) {
  ::setenv("TACSIM_FIXTURE_FAULT", fault.c_str(), 1);
  const std::string e = LoadError(Fixture("fixture_bad"));
  ::unsetenv("TACSIM_FIXTURE_FAULT");
  return e;
}

TEST(PluginLoad, NullThrowingAndTwiceRegisteringPluginsAreInputErrors) {
  RegisterBuiltinTactics();
  const size_t n = TacticRegistry().size();
  std::string e = LoadBad("null");
  EXPECT_NE(e.find("fixture_bad.so"), std::string::npos) << e;
  EXPECT_NE(e.find("names no registration function"), std::string::npos) << e;
  e = LoadBad("throws");
  EXPECT_NE(e.find("fixture_bad.so"), std::string::npos) << e;
  EXPECT_NE(e.find("registration failed: the fixture refuses"), std::string::npos) << e;
  e = LoadBad("twice");
  EXPECT_NE(e.find("fixture_bad.so"), std::string::npos) << e;
  EXPECT_NE(e.find("'fixture_twice' twice"), std::string::npos) << e;
  EXPECT_EQ(TacticRegistry().size(), n);
  EXPECT_EQ(TacticOrigin("fixture_twice"), "");
}

TEST(PluginLoad, EveryFieldOfTheAbiCheckIsChecked) {
  for (const char* fault : {"cxx_abi", "string_abi", "observation", "command", "context", "message", "entry"}) {
    const std::string e = LoadBad(fault);
    EXPECT_NE(e.find("fixture_bad.so"), std::string::npos) << fault << ": " << e;
    EXPECT_NE(e.find("built for another tacsim"), std::string::npos) << fault << ": " << e;
  }
  // The same library with nothing changed passes the check (and fails later, on its names).
  const std::string e = LoadBad("");
  EXPECT_EQ(e.find("built for another tacsim"), std::string::npos) << e;
  EXPECT_NE(e.find("'fixture_twice' twice"), std::string::npos) << e;
}

TEST(PluginLoad, MissingOrInvalidFileIsAnInputError) {
  EXPECT_NE(LoadError("/nonexistent/lib.so").find("cannot open"), std::string::npos);
  TempDir dir("tacsim_plugin_bad");
  std::ofstream(dir / "not_elf.so") << "not a shared object\n";
  const std::string e = LoadError(dir / "not_elf.so");
  EXPECT_NE(e.find("cannot load"), std::string::npos) << e;
}

// The CLI maps every plug-in error to exit code 2, from --plugin and from the scenario key.
TEST(PluginCli, ErrorsExitWithCode2) {
  const std::string bin = std::string(TACSIM_BINARY_DIR) + "/tools/tacsim";
  const std::string scene = std::string(TACSIM_SOURCE_DIR) + "/scenes/hover.yaml";
  TempDir dir("tacsim_plugin_cli");
  Shell r = Sh(bin + " run " + scene + " --out " + (dir / "out") + " --plugin " + Fixture("fixture_duplicate"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--plugin: plug-in"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("already registered by built-in"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::ofstream(dir / "s.yaml") << "duration_s: 1\nplugins: [missing.so]\n"
                                   "vehicles: [{name: q1, position_m: [0, 0, 0], tactic: {type: hover}}]\n";
  r = Sh(bin + " run " + (dir / "s.yaml") + " --out " + (dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("s.yaml:2: key 'plugins': plug-in library"), std::string::npos) << r.output;
  r = Sh(bin + " run " + scene + " --out " + (dir / "out") + " --plugin " + Fixture("fixture_abi"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = Sh(bin + " run " + scene + " --out " + (dir / "out") + " --plugin " + Fixture("fixture_noentry"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// A sweep validates and flies a plug-in tactic: the sweep's --plugin reaches every job (jobs.txt
// names it), every run flies the plug-in's tactic, and without the plug-in the sweep is refused
// up front (exit 2) instead of failing job by job.
TEST(PluginCli, SweepForwardsPluginsToEveryJob) {
  const std::string bin = std::string(TACSIM_BINARY_DIR) + "/tools/tacsim";
  TempDir dir("tacsim_plugin_sweep");
  std::ofstream(dir / "s.yaml") << "duration_s: 4\nflight: {takeoff_s: 2}\n"
                                   "vehicles: [{name: q1, position_m: [0, 0, 0], tactic: {type: fixture_hold}}]\n";
  std::ofstream(dir / "spec.yaml") << "scenario: s.yaml\ngrid: {flight.altitude_m: [0.5, 0.7]}\n";
  Shell r = Sh(bin + " --plugin " + Fixture("fixture_good") + " sweep " + (dir / "spec.yaml") + " --out " +
               (dir / "out") + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream jobs(dir / "out/jobs.txt");
  int n = 0;
  for (std::string line; std::getline(jobs, line); ++n) {
    EXPECT_NE(line.find("--plugin " + Fixture("fixture_good")), std::string::npos) << line;
  }
  EXPECT_EQ(n, 2);
  for (const char* run : {"run_0001", "run_0002"}) {
    std::ifstream info(dir / (std::string("out/") + run + "/run_info.json"));
    const std::string text((std::istreambuf_iterator<char>(info)), {});
    EXPECT_NE(text.find("\"tactic\": \"fixture_hold\""), std::string::npos) << run << ": " << text;
  }
  r = Sh(bin + " sweep " + (dir / "spec.yaml") + " --out " + (dir / "out2"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown tactic 'fixture_hold'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out2/run_0001"));
}

// Installs this build tree into a temporary prefix, builds tests/plugin/example against the
// install in its own folder, and flies it through the installed binary, loaded from the scenario
// key. The vehicle must fly the commanded circle: after two thirds of a lap its distance to the
// center stays within 0.1 m of the radius, and it goes round (more than half a turn).
TEST(PluginInstall, OutOfTreeTacticFliesThroughTheInstalledBinary) {
  TempDir dir("tacsim_plugin_install");
  const std::string src = TACSIM_SOURCE_DIR;
  Shell r = Sh("cmake --install " + std::string(TACSIM_BINARY_DIR) + " --prefix " + (dir / "prefix"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(dir / "prefix/include/tacsim/src/tactic/tactic.h"));
  ASSERT_TRUE(fs::exists(dir / "prefix/lib/cmake/tacsim/tacsimConfig.cmake"));
  r = Sh("cmake -S " + src + "/tests/plugin/example -B " + (dir / "example") +
         " -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=" + (dir / "prefix"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Sh("cmake --build " + (dir / "example"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string lib = dir / "example/example_orbit.so";
  ASSERT_TRUE(fs::exists(lib)) << r.output;
  // The scenario names the library itself (plugins: relative to the scenario file).
  std::ifstream in(src + "/tests/plugin/example/orbit.yaml");
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "orbit.yaml") << yaml << "plugins: [example/example_orbit.so]\n";
  r = Sh(dir / "prefix/bin/tacsim" + std::string(" run ") + (dir / "orbit.yaml") + " --out " + (dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const LogTable log = LogTable::Load(dir / "out/log.csv");
  const auto t = log.Column("t_s"), x = log.Column("q1.x_m"), y = log.Column("q1.y_m");
  const auto diag = log.Column("q1.orbit_r_m");
  const auto& mode = log.TextColumn("q1.mode");
  ASSERT_EQ(mode.back(), "orbit");
  double max_err = 0.0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 25.0) continue;  // 5 s take-off + 20 s (2/3 lap) to settle onto the circle
    const double r_k = std::hypot(x[k], y[k]);
    max_err = std::max(max_err, std::fabs(r_k - 0.8));
    EXPECT_NEAR(diag[k], r_k, 0.05);  // the tactic's own measure, from the mocap estimate
  }
  EXPECT_LT(max_err, 0.1);
  // 30 s of flight on a 30 s lap: the angle around the center covers more than half a turn.
  double total = 0.0, prev = std::atan2(y.front(), x.front());
  for (size_t k = 1; k < t.size(); ++k) {
    const double a = std::atan2(y[k], x[k]);
    total += std::remainder(a - prev, 2 * M_PI);
    prev = a;
  }
  EXPECT_GT(total, M_PI);
}

}  // namespace
}  // namespace tacsim
