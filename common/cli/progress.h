#pragma once
// Progress on stderr (stdout stays machine-readable). On a terminal the line is redrawn with
// '\r'; otherwise (cluster logs, pipes) plain lines are printed at growing intervals.
#include <chrono>
#include <string>

namespace bonnet {

class Progress {
 public:
  /// `total` steps; nothing is printed when `enabled` is false (--quiet).
  Progress(std::string label, long total, bool enabled);
  ~Progress();
  void update(long done);
  void finish();

 private:
  std::string label_;
  long total_;
  bool enabled_, tty_, finished_ = false;
  double next_fraction_ = 0.0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

/// Stage log lines on stderr: "bonnet-<stage>: message". Silent under --quiet.
class Log {
 public:
  static void configure(const std::string& program, bool quiet);
  static void info(const std::string& message);
  static bool quiet();
};

}  // namespace bonnet
