#include "cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace bonnet {

namespace {
std::string g_program = "bonnet";
bool g_quiet = false;
}  // namespace

void Log::configure(const std::string& program, bool quiet) {
  g_program = program;
  g_quiet = quiet;
}

void Log::info(const std::string& message) {
  if (!g_quiet) std::fprintf(stderr, "%s: %s\n", g_program.c_str(), message.c_str());
}

bool Log::quiet() {
  return g_quiet;
}

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1),
      enabled_(enabled && !Log::quiet()),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::update(long done) {
  if (!enabled_) return;
  const double frac = static_cast<double>(done) / total_;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (tty_) {
    if (std::chrono::duration<double>(now - last_draw_).count() < 0.1 && done < total_) return;
    last_draw_ = now;
    std::fprintf(stderr, "\r%s: %s %ld/%ld (%.0f%%) %.1fs", g_program.c_str(), label_.c_str(), done,
                 total_, 100 * frac, elapsed);
    std::fflush(stderr);
  } else if (frac >= next_fraction_) {
    // One plain line per 10%: cluster logs stay short and still show where a job is.
    std::fprintf(stderr, "%s: %s %ld/%ld (%.0f%%) %.1fs\n", g_program.c_str(), label_.c_str(), done,
                 total_, 100 * frac, elapsed);
    next_fraction_ = frac + 0.1;
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  if (tty_) {
    update(total_);
    std::fprintf(stderr, "\n");
  }
}

}  // namespace bonnet
