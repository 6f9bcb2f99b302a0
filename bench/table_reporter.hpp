// rotbench's console table: one row per device case, from Google Benchmark's own runs and
// aggregates (the median when there are repetitions), with each case's percent of the copy
// kernel measured in the same run. Progress goes to stderr as cases finish: cases done of the
// total, the time elapsed and an estimate of the time left.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

namespace rotbench {

class TableReporter : public benchmark::BenchmarkReporter {
 public:
  // counts: a --count-instructions run, whose rows show instructions and estimated cycles per
  // point instead of times (which are valgrind's).
  TableReporter(std::size_t cases, bool counts) : cases_(cases), counts_(counts) {}
  bool ReportContext(const Context& context) override;
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

 private:
  struct Row {
    double seconds = 0;  // median device time per iteration
    double e2e_seconds = 0;
    double cv = 0;  // coefficient of variation of the time over repetitions
    std::map<std::string, double> counters;
  };
  std::string progress() const;
  void print_counts() const;
  void print_times() const;

  std::size_t cases_;
  bool counts_;
  std::size_t done_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::vector<std::string> order_;
  std::map<std::string, Row> rows_;
  std::vector<std::string> errors_;
  std::vector<std::string> skipped_;
};

}  // namespace rotbench
