#include "src/sim/event_bus.h"

namespace tacsim {

thread_local int EventBus::slot_ = 0;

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
