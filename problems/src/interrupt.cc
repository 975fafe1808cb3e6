#include "concord/problems/interrupt.h"

#include <signal.h>  // sigaction (POSIX)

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

struct ScopedInterruptHandler::Previous {
  struct sigaction action {};
  bool saved = false;
};

ScopedInterruptHandler::ScopedInterruptHandler() : previous_(std::make_unique<Previous>()) {
  ClearInterrupt();
  struct sigaction ours {};
  ours.sa_handler = OnInterrupt;
  sigemptyset(&ours.sa_mask);
  previous_->saved = sigaction(SIGINT, &ours, &previous_->action) == 0;
}

ScopedInterruptHandler::~ScopedInterruptHandler() {
  if (previous_->saved) sigaction(SIGINT, &previous_->action, nullptr);
}

}  // namespace concord::problems
