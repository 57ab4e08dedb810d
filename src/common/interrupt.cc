#include "src/common/interrupt.h"

#include <csignal>
#include <cstring>

namespace tacsim {
namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void OnInterrupt(int sig) { g_signal.store(sig); }

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof(sa));
  sa.sa_handler = OnInterrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: waitpid() returns EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int InterruptSignal() { return g_signal.load(); }
const std::atomic<int>* InterruptFlag() { return &g_signal; }
void ClearInterrupt() { g_signal.store(0); }

void ThrowIfInterrupted(const std::string& what) {
  const int sig = InterruptSignal();
  if (sig == 0) return;
  throw Interrupted(sig, what + ": interrupted by " + (sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"));
}

}  // namespace tacsim
