// The runner's clocks and the order of the work within one physics step, declared in one place
// (Simulation's DeclareSchedule) and run from there: each task runs, in declared order, at the
// physics steps where its clock ticks. Describe() prints both, so the documentation of the step
// order and the clocks (ARCHITECTURE.md, `tacsim run --print-schedule`) comes from the code.
#ifndef TACSIM_SRC_SIM_SCHEDULE_H_
#define TACSIM_SRC_SIM_SCHEDULE_H_

#include <functional>
#include <string>
#include <vector>

namespace tacsim {

class Schedule {
 public:
  explicit Schedule(double physics_hz) : physics_hz_(physics_hz) {}

  // A clock ticking every `period` physics steps (>= 1), set by the scenario key `key`. A clock
  // that the runner does not drive (period 0: e.g. the motion-capture frames, timed inside each
  // vehicle's sensing model) is listed with its rate `rate_hz` and `what` it does. Returns its id.
  int AddClock(const std::string& name, long period, const std::string& key, double rate_hz = 0.0,
               const std::string& what = "");
  // The next task of a step: `run` at the steps where clock `clock` ticks. `what` says what it
  // does, for Describe().
  void AddTask(const std::string& name, int clock, const std::string& what, std::function<void()> run);

  // The tasks due at physics step `step`, in declared order.
  void Run(long step) const {
    for (const Task& t : tasks_) {
      if (step % t.period == 0) t.run();
    }
  }
  long period(int clock) const { return clocks_[clock].period; }

  // The clocks as a Markdown table, then the step order as a numbered list.
  std::string Describe() const;

 private:
  struct Clock {
    std::string name, key, what;
    long period;
    double rate_hz;
  };
  struct Task {
    std::string name, what;
    int clock;
    long period;
    std::function<void()> run;
  };
  double physics_hz_;
  std::vector<Clock> clocks_;
  std::vector<Task> tasks_;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SIM_SCHEDULE_H_
