// The declared schedule (src/sim/schedule.h): tasks run at the steps of their clocks in declared
// order; and what it prints for the default rates is what ARCHITECTURE.md says, so the document's
// clock table and step order cannot drift from the code.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "controllers/registry.h"
#include "src/io/scenario.h"
#include "src/sim/schedule.h"
#include "src/sim/simulation.h"
#include "src/yaml/yaml_reader.h"

namespace tacsim {
namespace {

TEST(Schedule, TasksRunAtTheirClocksStepsInDeclaredOrder) {
  Schedule s(100.0);
  const int every = s.AddClock("every", 1, "a"), second = s.AddClock("second", 2, "b"), third = s.AddClock("third", 3, "c");
  std::string ran;
  s.AddTask("b", second, "", [&] { ran += 'b'; });
  s.AddTask("a", every, "", [&] { ran += 'a'; });
  s.AddTask("c", third, "", [&] { ran += 'c'; });
  for (long step = 0; step < 7; ++step) {
    s.Run(step);
    ran += '|';
  }
  EXPECT_EQ(ran, "bac|a|ba|ac|ba|a|bac|");
  EXPECT_EQ(s.period(third), 3);
}

TEST(Schedule, DescribesClocksWithRatesAndTheStepOrder) {
  Schedule s(1000.0);
  const int physics = s.AddClock("physics", 1, "rates.physics_hz");
  const int slow = s.AddClock("slow", 250, "rates.slow_hz");
  s.AddClock("camera", 0, "camera.rate_hz", 30.0, "frames, timed elsewhere");
  s.AddTask("first", slow, "does one thing", [] {});
  s.AddTask("second", physics, "does another", [] {});
  EXPECT_EQ(s.Describe(),
            "| clock | every | rate | set by | what ticks |\n|---|---|---|---|---|\n"
            "| physics | 1 step | 1000 Hz | `rates.physics_hz` | second |\n"
            "| slow | 250 steps | 4 Hz | `rates.slow_hz` | first |\n"
            "| camera | - | 30 Hz | `camera.rate_hz` | frames, timed elsewhere |\n"
            "\nWithin one physics step, in this order:\n\n"
            "1. first (slow): does one thing\n"
            "2. second (physics): does another\n");
  EXPECT_THROW(s.AddTask("timeless", 2, "", [] {}), std::logic_error);  // a clock the runner does not drive
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream b;
  b << f.rdbuf();
  return b.str();
}

// The text ARCHITECTURE.md holds between its schedule markers.
std::string DocumentedSchedule() {
  const std::string doc = ReadFile(std::string(TACSIM_SOURCE_DIR) + "/ARCHITECTURE.md");
  const std::string begin = "<!-- schedule: `tacsim run --print-schedule` at the default rates -->\n";
  const std::string end = "<!-- end of schedule -->";
  const auto a = doc.find(begin), b = doc.find(end);
  if (a == std::string::npos || b == std::string::npos || b < a) return "(markers not found)";
  return doc.substr(a + begin.size(), b - a - begin.size());
}

TEST(Schedule, ArchitectureDocumentShowsWhatTheRunnerDeclares) {
  const std::string file = std::string(TACSIM_SOURCE_DIR) + "/scenes/defaults.yaml";
  const Scenario sc = ParseScenario(
      LoadYamlString("name: defaults\nworld: worlds/field.xml\nduration_s: 30\nvehicles:\n"
                     "  - {name: uav1, position_m: [0, 0, 0], tactic: {type: hover}}\n",
                     file),
      file);
  const Simulation sim(sc, MakeTactic);
  EXPECT_EQ(DocumentedSchedule(), sim.schedule().Describe());
}

}  // namespace
}  // namespace tacsim
