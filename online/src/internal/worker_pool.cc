#include "internal/worker_pool.h"

#include <system_error>

namespace concord::online::internal {

bool WorkerPool::Start(int parts) {
  Stop();
  parts_ = 1;
  if (parts <= 1) return parts == 1;
  stop_ = false;
  try {
    threads_.reserve(static_cast<std::size_t>(parts - 1));
    const std::uint64_t now = generation_;  // a new thread waits for the next Run(), not a past one
    for (int t = 1; t < parts; ++t) threads_.emplace_back([this, t, now] { Loop(t, now); });
  } catch (const std::system_error&) {
    Stop();
    return false;
  }
  parts_ = parts;
  return true;
}

void WorkerPool::Stop() noexcept {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
  parts_ = 1;
}

void WorkerPool::RunErased(int n, void* ctx, Fn fn) noexcept {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = fn, ctx_ = ctx, n_ = n;
    pending_ = parts_ - 1;
    ++generation_;
  }
  start_.notify_all();
  fn(ctx, Begin(0, parts_, n), Begin(1, parts_, n), 0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
}

void WorkerPool::Loop(int part, std::uint64_t seen) noexcept {
  for (;;) {
    Fn fn;
    void* ctx;
    int n;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      fn = fn_, ctx = ctx_, n = n_;
    }
    fn(ctx, Begin(part, parts_, n), Begin(part + 1, parts_, n), part);
    bool last;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last = --pending_ == 0;
    }
    if (last) done_.notify_one();
  }
}

}  // namespace concord::online::internal
