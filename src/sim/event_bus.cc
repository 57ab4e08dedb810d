#include "src/sim/event_bus.h"

namespace tacsim {

namespace {
// The calling thread's slot. Only this file touches it: a thread_local class member read by
// inline code in other files goes through a TLS wrapper that UBSan's null check misreads.
thread_local int slot_ = 0;
}  // namespace

void EventBus::SetSlot(int slot) { slot_ = slot; }

void EventBus::Emit(double t_s, const std::string& vehicle, const std::string& event, const std::string& detail) {
  if (!sink_) return;
  if (holding_) {
    held_[slot_].push_back(EventRecord{t_s, vehicle, event, detail});
  } else {
    sink_(EventRecord{t_s, vehicle, event, detail});
  }
}

void EventBus::Flush() {
  holding_ = false;
  for (auto& held : held_) {
    for (const auto& e : held) sink_(e);
    held.clear();
  }
}

void EventBus::ForEach(ThreadPool* pool, int n, const std::function<void(int)>& f) {
  if (!pool || pool->size() == 1) {
    for (int i = 0; i < n; ++i) f(i);  // events go out as they happen, in this same order
    return;
  }
  Hold();
  pool->ForEach(n, [&f](int i) {
    slot_ = i;
    f(i);
  });
  Flush();
}

}  // namespace tacsim
