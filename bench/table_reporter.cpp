#include "table_reporter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace rotbench {

namespace {

struct Name {
  std::string family, kernel, layout, points;
};

Name split(const std::string& s) {
  Name n;
  std::istringstream in(s);
  std::getline(in, n.family, '/');
  std::getline(in, n.kernel, '/');
  std::getline(in, n.layout, '/');
  std::getline(in, n.points, '/');
  return n;
}

// 75 -> "1m15s", 9 -> "9s".
std::string clock_text(double seconds) {
  const long s = std::lround(seconds);
  return s >= 60 ? std::to_string(s / 60) + "m" + std::to_string(s % 60) + "s"
                 : std::to_string(s) + "s";
}

double seconds_of(const benchmark::BenchmarkReporter::Run& run) {
  return run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
}

}  // namespace

bool TableReporter::ReportContext(const Context&) { return true; }

void TableReporter::ReportRuns(const std::vector<Run>& runs) {
  for (const Run& run : runs) {
    // function_name drops Google Benchmark's /manual_time and /real_time suffixes.
    const std::string name = run.run_name.function_name;
    if (run.error_occurred) {
      // Reported once per case, not per repetition; a case the device cannot run is skipped.
      const std::string_view prefix = "skipped: ";
      const bool skipped = run.error_message.starts_with(prefix);
      const std::string why = skipped ? run.error_message.substr(prefix.size()) : run.error_message;
      auto& list = skipped ? skipped_ : errors_;
      std::string line = name;
      line.append(": ").append(why);
      if (std::find(list.begin(), list.end(), line) != list.end()) continue;
      list.push_back(std::move(line));
      std::cerr << "rotbench: " << name << (skipped ? " skipped: " : " failed: ") << why << "\n";
      continue;
    }
    const bool single = run.run_type == Run::RT_Iteration && run.repetitions <= 1;
    const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
    const bool cv = run.run_type == Run::RT_Aggregate && run.aggregate_name == "cv";
    if (!rows_.contains(name)) order_.push_back(name);
    Row& row = rows_[name];
    if (cv) row.cv = run.GetAdjustedRealTime();
    if (!single && !median) continue;
    row.seconds = seconds_of(run);
    for (const auto& [key, counter] : run.counters) row.counters[key] = counter.value;
    row.e2e_seconds =
        row.counters.contains("e2e_seconds") ? row.counters["e2e_seconds"] : row.seconds;
    ++done_;
    if (counts_) {
      std::fprintf(stderr, "[%zu/%zu] %s: %.1f instructions per point%s\n", done_, cases_,
                   name.c_str(), row.counters["instructions_per_point"], progress().c_str());
    } else {
      std::fprintf(stderr, "[%zu/%zu] %s: %.3f ms%s\n", done_, cases_, name.c_str(),
                   row.seconds * 1e3, progress().c_str());
    }
  }
}

// "  (1m15s elapsed, about 3m40s left)": the time left at the mean pace of the cases done.
std::string TableReporter::progress() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string text = "  (" + clock_text(elapsed) + " elapsed";
  if (done_ > 0 && done_ < cases_) {
    const double left = elapsed / static_cast<double>(done_) * static_cast<double>(cases_ - done_);
    text += ", about " + clock_text(left) + " left";
  }
  return text + ")";
}

void TableReporter::print_counts() const {
  std::printf("%-24s %-7s %10s %14s %14s %10s %7s\n", "case", "layout", "points", "instr/point",
              "est. cycles/pt", "max err", "bound");
  for (const std::string& name : order_) {
    const Name n = split(name);
    const Row& row = rows_.at(name);
    if (row.counters.empty()) continue;
    const std::string label = n.family == "gpu" ? n.kernel : n.family + "/" + n.kernel;
    const double err = row.counters.contains("bounded_err") ? row.counters.at("bounded_err")
                                                            : row.counters.at("max_err_eps");
    std::printf("%-24s %-7s %10s %14.2f %14.2f %10.3g %7.3g\n", label.c_str(), n.layout.c_str(),
                n.points.c_str(), row.counters.at("instructions_per_point"),
                row.counters.at("estimated_cycles_per_point"), err,
                row.counters.at("error_bound_eps"));
  }
  std::printf(
      "(instructions and estimated cycles per point of one run, counted by callgrind: the host's "
      "submission and wait, the driver and the JIT code on every thread; errors as in a timed "
      "run)\n");
}

void TableReporter::Finalize() {
  if (counts_) {
    print_counts();
  } else {
    print_times();
  }
  for (const std::string& e : skipped_) std::printf("SKIPPED %s\n", e.c_str());
  for (const std::string& e : errors_) std::printf("FAILED %s\n", e.c_str());
  std::fflush(stdout);
}

void TableReporter::print_times() const {
  std::printf("%-24s %-7s %10s %10s %10s %9s %8s %8s %10s %7s\n", "kernel", "layout", "points",
              "median ms", "e2e ms", "Gpoint/s", "GB/s", "% copy", "max err", "bound");
  for (const std::string& name : order_) {
    const Name n = split(name);
    const Row& row = rows_.at(name);
    if (row.counters.empty()) continue;
    char pct[16] = "-";
    if (const auto dim = row.counters.find("dim"); dim != row.counters.end()) {
      const std::string ceiling_kernel = dim->second == 3 ? "copy" : "copy2";
      const std::string ceiling = n.family + "/" + ceiling_kernel + "/" + n.layout + "/" + n.points;
      if (auto c = rows_.find(ceiling); c != rows_.end() && !c->second.counters.empty()) {
        std::snprintf(pct, sizeof pct, "%.0f%%",
                      100.0 * row.counters.at("bytes_per_second") /
                          c->second.counters.at("bytes_per_second"));
      }
    } else if (const auto f = row.counters.find("fraction_of_copy"); f != row.counters.end()) {
      // A record kernel: its bandwidth over the packed copy kernel's at the same point count.
      std::snprintf(pct, sizeof pct, "%.0f%%", 100.0 * f->second);
    }
    // A record kernel's elements (chains and fractals run fewer than the points asked for).
    const std::string points =
        row.counters.contains("dim")
            ? n.points
            : std::to_string(static_cast<long long>(row.counters.at("points")));
    const std::string label = n.family == "gpu" ? n.kernel : n.family + "/" + n.kernel;
    const double err = row.counters.contains("bounded_err") ? row.counters.at("bounded_err")
                                                            : row.counters.at("max_err_eps");
    std::printf("%-24s %-7s %10s %10.3f %10.3f %9.3f %8.2f %8s %10.3g %7.3g\n", label.c_str(),
                n.layout.c_str(), points.c_str(), row.seconds * 1e3, row.e2e_seconds * 1e3,
                row.counters.at("points_per_second") * 1e-9,
                row.counters.at("bytes_per_second") * 1e-9, pct, err,
                row.counters.at("error_bound_eps"));
  }
  std::printf(
      "(median ms: device time from timestamp queries; e2e: host submit to fence; GB/s read + "
      "written; %% copy: of the copy kernel of the same family, layout and points in this run; "
      "errors against the float64 oracle, in eps*(|v| + |t|), t the translation of mat4, or for "
      "record kernels in the unit "
      "`rotbench kernels` gives)\n");
}

}  // namespace rotbench
