#include "src/sim/schedule.h"

#include <cstdio>
#include <stdexcept>
#include <utility>

namespace tacsim {
namespace {

std::string Hz(double hz) {
  char b[32];
  std::snprintf(b, sizeof(b), "%g Hz", hz);
  return b;
}

}  // namespace

int Schedule::AddClock(const std::string& name, long period, const std::string& key, double rate_hz,
                       const std::string& what) {
  if (period < 0) throw std::logic_error("Schedule: clock " + name + " has a negative period");
  clocks_.push_back({name, key, what, period, period > 0 ? physics_hz_ / period : rate_hz});
  return static_cast<int>(clocks_.size()) - 1;
}

void Schedule::AddTask(const std::string& name, int clock, const std::string& what, std::function<void()> run) {
  if (clock < 0 || clock >= static_cast<int>(clocks_.size()) || clocks_[clock].period < 1 || !run) {
    throw std::logic_error("Schedule: task " + name + " needs a clock the runner drives and something to run");
  }
  tasks_.push_back({name, what, clock, clocks_[clock].period, std::move(run)});
}

std::string Schedule::Describe() const {
  std::string s = "| clock | every | rate | set by | what ticks |\n|---|---|---|---|---|\n";
  for (size_t c = 0; c < clocks_.size(); ++c) {
    const Clock& k = clocks_[c];
    std::string ticks;
    for (const Task& t : tasks_) {
      if (t.clock == static_cast<int>(c)) ticks += (ticks.empty() ? "" : ", ") + t.name;
    }
    if (!k.what.empty()) ticks += (ticks.empty() ? "" : "; ") + k.what;
    const std::string every = k.period == 0 ? "-" : k.period == 1 ? "1 step" : std::to_string(k.period) + " steps";
    s += "| " + k.name + " | " + every + " | " + Hz(k.rate_hz) + " | `" + k.key + "` | " + ticks + " |\n";
  }
  s += "\nWithin one physics step, in this order:\n\n";
  for (size_t i = 0; i < tasks_.size(); ++i) {
    const Task& t = tasks_[i];
    s += std::to_string(i + 1) + ". " + t.name + " (" + clocks_[t.clock].name + "): " + t.what + "\n";
  }
  return s;
}

}  // namespace tacsim
