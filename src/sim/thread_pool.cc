#include "src/sim/thread_pool.h"

#include <algorithm>

namespace tacsim {

int ThreadPool::Resolve(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

ThreadPool::ThreadPool(int threads) : size_(Resolve(threads)) {
  for (int w = 1; w < size_; ++w) workers_.emplace_back([this, w] { Worker(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  workers_.clear();  // joins
}

// Thread w of size_ takes [w n / size_, (w + 1) n / size_).
void ThreadPool::RunChunk(int w) const {
  const long lo = static_cast<long>(w) * n_ / size_, hi = static_cast<long>(w + 1) * n_ / size_;
  for (long i = lo; i < hi; ++i) (*f_)(static_cast<int>(i));
}

namespace {

// Spins (yielding) until done() or kSpin has passed; returns done().
template <typename Done>
bool SpinUntil(std::chrono::microseconds spin, const Done& done) {
  const auto until = std::chrono::steady_clock::now() + spin;
  for (int k = 0;; ++k) {
    if (done()) return true;
    if ((k & 63) == 63 && std::chrono::steady_clock::now() > until) return done();
    std::this_thread::yield();
  }
}

}  // namespace

void ThreadPool::ForEach(int n, const std::function<void(int)>& f) {
  if (size_ == 1 || n <= 1) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
  dispatches_.fetch_add(1, std::memory_order_relaxed);
  n_ = n;
  f_ = &f;
  pending_.store(size_ - 1, std::memory_order_relaxed);
  {
    // Under the lock, so a worker about to sleep sees either the old generation and is woken, or
    // the new one; the release publishes n_, f_ and pending_ to the spinning ones.
    std::lock_guard<std::mutex> lock(mu_);
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_cv_.notify_all();
  RunChunk(0);
  auto done = [this] { return pending_.load(std::memory_order_acquire) == 0; };
  if (!SpinUntil(kSpin, done)) {
    std::unique_lock<std::mutex> lock(mu_);
    done_cv_.wait(lock, done);
  }
  f_ = nullptr;
}

void ThreadPool::Worker(int w) {
  long seen = 0;
  for (;;) {
    auto started = [&] { return generation_.load(std::memory_order_acquire) != seen; };
    if (!SpinUntil(kSpin, started)) {
      std::unique_lock<std::mutex> lock(mu_);
      start_cv_.wait(lock, [&] { return stop_ || started(); });
      if (stop_) return;
    }
    seen = generation_.load(std::memory_order_acquire);
    RunChunk(w);  // an exception escaping a worker thread terminates the process
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mu_);  // the caller either sees 0 or is waiting: wake it
      done_cv_.notify_one();
    }
  }
}

}  // namespace tacsim
