// A long run's progress on stderr, so that the table and the JSON stay clean: the case running
// now when it starts, and each case as it finishes, with cases done of the total, the time
// elapsed and an estimate of the time left. On a terminal the running line is rewritten in
// place; in a log it is a line of its own.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace rotbench {

class Progress {
 public:
  // total: the run's cases; done: those a resumed run's journal holds.
  Progress(std::size_t total, std::size_t done);
  void started(const std::string& name);
  void finished(const std::string& name, const std::string& summary);
  // Ends a running line left on a terminal, before other output.
  void clear_running_line();

 private:
  std::string times() const;

  std::size_t total_;
  std::size_t done_;
  std::size_t done_here_ = 0;  // finished in this process: the pace of the estimate
  bool terminal_;
  bool running_shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace rotbench
