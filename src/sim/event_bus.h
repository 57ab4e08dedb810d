// The run's events (mode switches, packets, crashes, faults, safety) to one sink, with the
// deferral the thread pool needs: while the bus holds, an event goes to the slot of the work the
// calling thread runs (SetSlot, e.g. the vehicle's index), and Flush() emits the slots in order,
// each in the order its events came, which is the order a serial loop would have emitted them.
#ifndef TACSIM_SRC_SIM_EVENT_BUS_H_
#define TACSIM_SRC_SIM_EVENT_BUS_H_

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "src/sim/thread_pool.h"

namespace tacsim {

struct EventRecord {
  double t_s;
  std::string vehicle, event, detail;
};

class EventBus {
 public:
  // Receives every event as it happens (or when it is flushed). Unset: events are dropped.
  void SetSink(std::function<void(const EventRecord&)> sink) { sink_ = std::move(sink); }
  bool active() const { return static_cast<bool>(sink_); }
  void SetSlots(int slots) { held_.resize(slots); }

  void Emit(double t_s, const std::string& vehicle, const std::string& event, const std::string& detail);
  // From now on events are held, each in the calling thread's slot, until Flush().
  void Hold() { holding_ = true; }
  static void SetSlot(int slot);
  // Every held event in slot order, then events go out as they happen again.
  void Flush();
  // f(i) for i in [0, n) on `pool` (nullptr, or one thread: serially, events as they happen),
  // the events of f(i) held in slot i and flushed at the end.
  void ForEach(ThreadPool* pool, int n, const std::function<void(int)>& f);

 private:
  std::function<void(const EventRecord&)> sink_;
  bool holding_ = false;
  std::vector<std::vector<EventRecord>> held_;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SIM_EVENT_BUS_H_
