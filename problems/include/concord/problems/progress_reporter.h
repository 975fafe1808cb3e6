#pragma once
// Progress of a long run on a terminal: one line on stderr rewritten in
// place ("simulate thesis_ch3  42% t = 12.6 s"). Silent when disabled —
// with --json or when stderr is not a terminal (the default rule).

#include <chrono>
#include <string>

namespace concord::problems {

class ProgressReporter {
 public:
  // enabled = !json && isatty(stderr) when `automatic` is true.
  static ProgressReporter Automatic(bool json);
  explicit ProgressReporter(bool enabled) : enabled_(enabled) {}
  ~ProgressReporter();

  bool enabled() const { return enabled_; }
  // Starts a task (prints its name).
  void Begin(const std::string& task);
  // fraction in [0, 1]; at most ~10 updates per second are drawn.
  void Update(double fraction, const std::string& detail = "");
  // Ends the task's line.
  void End(const std::string& detail = "");
  // Number of lines drawn (for tests).
  int draws() const { return draws_; }

 private:
  bool enabled_ = false;
  bool open_ = false;
  int draws_ = 0;
  std::string task_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace concord::problems
