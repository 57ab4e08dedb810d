// SIGINT and SIGTERM for long commands (run, sweep, render, sysid): the handler only records the
// signal; loops poll InterruptFlag() (Simulation::SetStopFlag) and stop at the next physics step
// or frame, the command writes its outputs up to that time, marked interrupted, and exits with
// 128 + the signal (130 for SIGINT, 143 for SIGTERM), the shell's convention.
#ifndef TACSIM_SRC_COMMON_INTERRUPT_H_
#define TACSIM_SRC_COMMON_INTERRUPT_H_

#include <atomic>
#include <stdexcept>
#include <string>

namespace tacsim {

// Installs the SIGINT/SIGTERM handlers (idempotent). Without SA_RESTART, so a blocking waitpid()
// returns EINTR and the caller can forward the signal to its child.
void InstallInterruptHandlers();
// The signal received (SIGINT, SIGTERM), 0 if none.
int InterruptSignal();
// The flag loops poll; non-zero once a signal arrived.
const std::atomic<int>* InterruptFlag();
// For tests: forget a recorded signal.
void ClearInterrupt();

// Thrown by a command after it has written its interrupted outputs; main() exits with ExitCode().
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }
  int ExitCode() const { return 128 + signal_; }

 private:
  int signal_;
};

// Throws Interrupted if a signal arrived ("<what>: interrupted by SIGTERM").
void ThrowIfInterrupted(const std::string& what);

}  // namespace tacsim

#endif  // TACSIM_SRC_COMMON_INTERRUPT_H_
