// What a resumed run takes from its journal into the results file, checked as strictly as what it
// writes itself: the checksums (journal.hpp) tell a damaged line from the one written, these
// checks a line that rotbench could not have written for this run (a journal edited by hand and
// its checksums made again, or one of another build's format) from one it could.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "output/journal.hpp"

namespace rotbench {

// What this run writes, for its journal's cases to be checked against.
struct RunShape {
  std::vector<std::string> cases;  // every case of the run
  long repetitions = 1;            // each case's, as the command asks
  bool aggregates_only = false;    // --benchmark_*_aggregates_only: no repetitions reported
  std::string context;             // the head of the file as this process writes it
};

// The shape from the run's cases, Google Benchmark's arguments (last flag wins, as it reads
// them) and this process's head of the file.
RunShape run_shape(std::vector<std::string> cases, const std::vector<std::string>& benchmark_args,
                   std::string context);

// One-line Error (usage), naming the journal's line, unless the journal's context is the head of
// a file this run could write and each of its cases is one of the run's, once, with the entries
// of exactly that case an uninterrupted run writes: its repetitions and their aggregates.
void check_journal(const std::filesystem::path& path, const Journal& journal, const RunShape& run);

}  // namespace rotbench
