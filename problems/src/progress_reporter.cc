#include "concord/problems/progress_reporter.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace concord::problems {

ProgressReporter ProgressReporter::Automatic(bool json) { return ProgressReporter(!json && isatty(STDERR_FILENO)); }

ProgressReporter::~ProgressReporter() {
  if (open_) End();
}

void ProgressReporter::Begin(const std::string& task) {
  if (open_) End();
  task_ = task;
  open_ = true;
  last_ = {};
  if (!enabled_) return;
  std::fprintf(stderr, "\r%s ...\x1b[K", task_.c_str());
  std::fflush(stderr);
  ++draws_;
}

void ProgressReporter::Update(double fraction, const std::string& detail) {
  if (!enabled_ || !open_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const int pct = static_cast<int>(100.0 * std::clamp(fraction, 0.0, 1.0));
  std::fprintf(stderr, "\r%s %3d%% %s\x1b[K", task_.c_str(), pct, detail.c_str());
  std::fflush(stderr);
  ++draws_;
}

void ProgressReporter::End(const std::string& detail) {
  if (!open_) return;
  open_ = false;
  if (!enabled_) return;
  std::fprintf(stderr, "\r%s done %s\x1b[K\n", task_.c_str(), detail.c_str());
  std::fflush(stderr);
  ++draws_;
}

}  // namespace concord::problems
