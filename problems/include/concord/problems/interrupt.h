#pragma once
// SIGINT during a long `simulate` or `reproduce`: the first one asks the run
// to stop at its next step; the runner then records what ran and writes a
// consistent results folder whose summary says `interrupted` (exit status
// 1). A second SIGINT ends the process at once (the default action).

namespace concord::problems {

// Installs the handler (the command line does, once).
void InstallInterruptHandler();
// Whether a stop was asked for since the last ClearInterrupt().
bool InterruptRequested();
// What the handler does, for callers that stop a run without a signal.
void RequestInterrupt();
void ClearInterrupt();

}  // namespace concord::problems
