// What Google Benchmark reports to as a run goes: each finished case's entries go to the table,
// to the progress lines and, with --json FILE, to the journal (journal.hpp); when the run
// completes FILE is written from the journal's cases and this run's, in the run's case order,
// exactly as Google Benchmark's JSONReporter writes a file (report/output.hpp says where it goes).
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "output/journal.hpp"
#include "output/progress.hpp"
#include "output/results_table.hpp"
#include "report/output.hpp"

namespace rotbench {

// --json FILE: the journal of this run, and the file it makes.
struct JsonOutput {
  OutputTarget target;
  std::filesystem::path path;  // the file (target.path): FILE.partial is its journal
  bool journal = true;         // false for a stream: written once, at the end, and no --resume
  RunIdentity identity;
  std::optional<Journal> resumed;       // the interrupted run this one goes on with
  std::vector<std::string> case_order;  // every case of the run, in its order
  std::size_t kill_during_append = 0;   // test hook (JournalWriter::kill_during_append)
  std::string note;  // what --resume makes of its journal, said once the run's process is known
};

class RunReporter : public benchmark::BenchmarkReporter {
 public:
  RunReporter(ResultsTable& table, Progress& progress, std::optional<JsonOutput> json);
  ~RunReporter() override;
  bool ReportContext(const Context& context) override;
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;
  // Writes FILE, when there is one, from what was reported (also for a resumed run whose
  // journal held every case, where Google Benchmark runs nothing).
  void write_json() const;

 private:
  void add_case(const std::string& name, const std::string& text);

  ResultsTable& table_;
  Progress& progress_;
  std::optional<JsonOutput> json_;
  std::string context_;  // the JSON file's head
  std::unique_ptr<JournalWriter> journal_;
  std::map<std::string, std::string> entries_;  // case -> its entries' text
  std::set<std::string> from_journal_;          // the cases the file takes from the journal
  std::set<std::string> journaled_;             // the cases the journal keeps
  std::string pending_name_;                    // a case whose aggregates are still to come
  std::string pending_text_;
};

}  // namespace rotbench
