// rotbench's console table: one row per device case, from the case's Google Benchmark JSON
// entries (the median when there are repetitions), with each case's percent of the copy kernel
// measured in the same run. A resumed run's table has the journal's cases too.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rotbench {

class ResultsTable {
 public:
  // counts: a --count-instructions run, whose rows show instructions and estimated cycles per
  // point instead of times (which are valgrind's).
  explicit ResultsTable(bool counts) : counts_(counts) {}
  // One case's entries (gb_json.hpp's parse_lenient of them); returns its progress summary
  // ("1.234 ms"), or "" for a case that failed or was skipped (said on stderr here).
  std::string add(const nlohmann::json& runs);
  void print() const;
  // "NAME: why", one per case.
  const std::vector<std::string>& failed() const { return errors_; }
  const std::vector<std::string>& skipped() const { return skipped_; }

 private:
  struct Row {
    double seconds = 0;  // median device time per iteration
    double e2e_seconds = 0;
    std::map<std::string, double> counters;
  };
  void print_counts() const;
  void print_times() const;

  bool counts_;
  std::vector<std::string> order_;
  std::map<std::string, Row> rows_;
  std::vector<std::string> errors_;
  std::vector<std::string> skipped_;
};

}  // namespace rotbench
