#pragma once
// SIGINT during a long `simulate` or `reproduce`: the first one asks the run
// to stop at its next step; the runner then records what ran and writes a
// consistent results folder whose summary says `interrupted` (exit status
// 1). A second SIGINT ends the process at once (the default action).

#include <memory>

namespace concord::problems {

// Installs the handler (the command line does, once).
void InstallInterruptHandler();
// Whether a stop was asked for since the last ClearInterrupt().
bool InterruptRequested();
// What the handler does, for callers that stop a run without a signal.
void RequestInterrupt();
void ClearInterrupt();

// For a process that embeds the runners (the Python door): while this object
// lives, SIGINT asks the run to stop as it does on the command line (the flag
// is cleared first); its destructor puts back the handler that was there
// before (Python's own), so a second SIGINT ends the process only while a run
// is going. Create it on the thread that receives SIGINT (the main thread).
class ScopedInterruptHandler {
 public:
  ScopedInterruptHandler();
  ~ScopedInterruptHandler();
  ScopedInterruptHandler(const ScopedInterruptHandler&) = delete;
  ScopedInterruptHandler& operator=(const ScopedInterruptHandler&) = delete;

 private:
  struct Previous;
  std::unique_ptr<Previous> previous_;
};

}  // namespace concord::problems
