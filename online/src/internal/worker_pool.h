#pragma once
// A fixed team of worker threads, made once (in a controller's Setup()), for
// loops over an index range: Run(n, f) calls f(begin, end, part) on the
// `parts()` contiguous parts of [0, n) — part t is [t·n/T, (t+1)·n/T), run by
// worker t, part 0 by the calling thread — and returns when every part is
// done. Which thread runs a part never changes what it computes, so a caller
// whose parts write disjoint outputs gets the same bits for any team size.
// Run() neither allocates nor throws (f is passed by address).

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace concord::online::internal {

class WorkerPool {
 public:
  WorkerPool() = default;
  ~WorkerPool() { Stop(); }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Makes parts − 1 threads (parts ≥ 1; 1: no thread, Run() calls f once).
  // Allocates. False (and one part) when a thread cannot be made.
  bool Start(int parts);
  int parts() const { return parts_; }

  template <class F>
  void Run(int n, F& f) noexcept {
    if (parts_ == 1) {
      f(0, n, 0);
      return;
    }
    RunErased(n, &f, [](void* ctx, int begin, int end, int part) { (*static_cast<F*>(ctx))(begin, end, part); });
  }

 private:
  using Fn = void (*)(void*, int, int, int);
  void RunErased(int n, void* ctx, Fn fn) noexcept;
  void Loop(int part, std::uint64_t seen) noexcept;
  void Stop() noexcept;
  static int Begin(int part, int parts, int n) { return static_cast<int>(static_cast<std::int64_t>(n) * part / parts); }

  int parts_ = 1;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  Fn fn_ = nullptr;
  void* ctx_ = nullptr;
  int n_ = 0;
};

}  // namespace concord::online::internal
