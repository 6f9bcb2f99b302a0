// A --count-instructions process's set-up of a point count's cases (suite/instruction_count.hpp).
#include "common/error.hpp"
#include "suite/cached.hpp"
#include "suite/instruction_count.hpp"

namespace rotbench {

// Each switch of callgrind's instrumentation discards every translation valgrind has made, and
// compiling a shader then costs seconds: a count run compiles and checks every device case of a
// point count with the instrumentation off, then switches it on once for all of their counts. A
// case whose set-up fails here is set up again, and fails, in its own benchmark.
void Suite::prepare_counts(std::size_t n) {
  if (counted_points_ == n) return;
  set_instrumentation(false);
  release_all_but(n);
  for (const auto& [family, kernel, layout, points] : registered_points_) {
    if (points != n) continue;
    try {
      checked_run(family, *kernel, layout, n);
    } catch (const Error&) {  // NOLINT(bugprone-empty-catch): reported by the case itself
    }
  }
  for (const auto& [kernel, points] : registered_records_) {
    if (points != n || missing_feature(context_.info(), *kernel)) continue;
    try {
      record_setup(*kernel, n);
    } catch (const Error&) {  // NOLINT(bugprone-empty-catch): reported by the case itself
    }
  }
  set_instrumentation(true);
  counted_points_ = n;
}

// A device case's first step: a count run sets up every case of its point count at once, a timed
// run releases the cases of the others.
void Suite::enter_point_count(std::size_t n) {
  if (counting_instructions()) {
    prepare_counts(n);
  } else {
    release_all_but(n);
  }
}

}  // namespace rotbench
