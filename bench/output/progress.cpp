#include "output/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace rotbench {

namespace {

// 75 -> "1m15s", 9 -> "9s".
std::string clock_text(double seconds) {
  const long s = std::lround(seconds);
  return s >= 60 ? std::to_string(s / 60) + "m" + std::to_string(s % 60) + "s"
                 : std::to_string(s) + "s";
}

}  // namespace

Progress::Progress(std::size_t total, std::size_t done)
    : total_(total), done_(done), terminal_(isatty(STDERR_FILENO) == 1) {}

// "(1m15s elapsed, about 3m40s left)": the time left at the mean pace of the cases this process
// finished.
std::string Progress::times() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string text = "(";
  text.append(clock_text(elapsed)).append(" elapsed");
  if (done_here_ > 0 && done_ < total_) {
    const double left =
        elapsed / static_cast<double>(done_here_) * static_cast<double>(total_ - done_);
    text.append(", about ").append(clock_text(left)).append(" left");
  }
  return text.append(")");
}

void Progress::started(const std::string& name) {
  std::fprintf(stderr, "%s[%zu/%zu done] running %s  %s%s", terminal_ ? "\r\033[K" : "", done_,
               total_, name.c_str(), times().c_str(), terminal_ ? "" : "\n");
  running_shown_ = terminal_;
  std::fflush(stderr);
}

void Progress::finished(const std::string& name, const std::string& summary) {
  ++done_;
  ++done_here_;
  clear_running_line();
  std::fprintf(stderr, "[%zu/%zu] %s%s%s  %s\n", done_, total_, name.c_str(),
               summary.empty() ? "" : ": ", summary.c_str(), times().c_str());
  std::fflush(stderr);
}

void Progress::clear_running_line() {
  if (running_shown_) std::fprintf(stderr, "\r\033[K");
  running_shown_ = false;
}

}  // namespace rotbench
