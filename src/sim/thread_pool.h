// A fixed pool of worker threads for the runner's per-vehicle work (src/sim/simulation.cc).
// ForEach(n, f) runs f(i) for every i in [0, n) and returns when all are done; the calling
// thread takes a share. Indices are split into contiguous chunks, one per thread; since each
// f(i) writes only what belongs to vehicle i, the result does not depend on the thread count or
// on which thread ran which index. With one thread nothing is started and f runs inline, in
// index order. f must not throw (the control loop never throws); if it does anyway, the run is
// terminated rather than left with a half-updated team.
// The runner calls ForEach a thousand times per simulated second or more, with little serial
// work in between, and waking a sleeping thread costs tens of microseconds on a virtual machine.
// So a worker that has just finished spins (yielding the core) for up to kSpin before it sleeps,
// and so does the caller waiting for the workers.
#ifndef TACSIM_SRC_SIM_THREAD_POOL_H_
#define TACSIM_SRC_SIM_THREAD_POOL_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tacsim {

class ThreadPool {
 public:
  // threads <= 0: the number of cores (std::thread::hardware_concurrency, at least 1).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return size_; }
  // The thread count `threads` resolves to (<= 0: the number of cores).
  static int Resolve(int threads);

  void ForEach(int n, const std::function<void(int)>& f);
  // ForEach calls handed to the workers (more than one thread, n > 1), over every pool in the
  // process: a test hook that tells a parallel run from a serial one.
  static long Dispatches() { return dispatches_.load(std::memory_order_relaxed); }

 private:
  void Worker(int w);
  void RunChunk(int w) const;

  static constexpr std::chrono::microseconds kSpin{200};

  int size_ = 1;
  std::vector<std::jthread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  std::atomic<long> generation_{0};  // bumped once per ForEach (under mu_)
  std::atomic<int> pending_{0};      // workers still running the current generation
  bool stop_ = false;                // under mu_
  int n_ = 0;
  const std::function<void(int)>* f_ = nullptr;
  static inline std::atomic<long> dispatches_{0};
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SIM_THREAD_POOL_H_
