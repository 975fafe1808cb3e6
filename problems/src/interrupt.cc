#include "concord/problems/interrupt.h"

#include <atomic>
#include <csignal>

namespace concord::problems {
namespace {

std::atomic<bool> requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void OnInterrupt(int) {
  requested.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second SIGINT ends the process
}

}  // namespace

void InstallInterruptHandler() { std::signal(SIGINT, OnInterrupt); }
bool InterruptRequested() { return requested.load(); }
void RequestInterrupt() { requested.store(true); }
void ClearInterrupt() { requested.store(false); }

}  // namespace concord::problems
