#include "output/results_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>

#include "output/gb_json.hpp"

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

// "max err" and "bound": the figure the bound bounds; "-" for a case without them (a
// compute-only build, whose output is a sum).
std::string error_columns(const std::map<std::string, double>& counters) {
  const auto bounded = counters.find("bounded_err");
  const auto max = counters.find("max_err_eps");
  const auto bound = counters.find("error_bound_eps");
  char text[32];
  if (bound == counters.end()) {
    std::snprintf(text, sizeof text, "%10s %7s", "-", "-");
  } else {
    const double err = bounded != counters.end() ? bounded->second : max->second;
    std::snprintf(text, sizeof text, "%10.3g %7.3g", err, bound->second);
  }
  return text;
}

double seconds_of(const nlohmann::json& entry) {
  const std::string unit = entry.value("time_unit", "ns");
  const double per_second = unit == "s" ? 1 : unit == "ms" ? 1e3 : unit == "us" ? 1e6 : 1e9;
  return entry.value("real_time", 0.0) / per_second;
}

}  // namespace

std::string ResultsTable::add(const nlohmann::json& runs) {
  std::string summary;
  for (const nlohmann::json& entry : runs) {
    const std::string name = case_of(entry);
    if (entry.value("error_occurred", false)) {
      // Reported once per case, not per repetition; a case the device cannot run is skipped.
      const std::string message = entry.value("error_message", "");
      const std::string_view prefix = "skipped: ";
      const bool skipped = message.starts_with(prefix);
      const std::string why = skipped ? message.substr(prefix.size()) : message;
      auto& list = skipped ? skipped_ : errors_;
      std::string line = name;
      line.append(": ").append(why);
      if (std::find(list.begin(), list.end(), line) != list.end()) continue;
      list.push_back(std::move(line));
      std::cerr << "rotbench: " << name << (skipped ? " skipped: " : " failed: ") << why << "\n";
      continue;
    }
    const std::string type = entry.value("run_type", "");
    const bool single = type == "iteration" && entry.value("repetitions", 1) <= 1;
    const bool median = type == "aggregate" && entry.value("aggregate_name", "") == "median";
    if (!single && !median) continue;
    if (!rows_.contains(name)) order_.push_back(name);
    Row& row = rows_[name];
    row.seconds = seconds_of(entry);
    // Every number of the entry, its counters among them (the table reads counters by name).
    for (const auto& [key, value] : entry.items()) {
      // A bare NaN or Infinity was read as null.
      if (value.is_number()) row.counters[key] = value.get<double>();
      if (value.is_null()) row.counters[key] = std::numeric_limits<double>::quiet_NaN();
    }
    row.e2e_seconds =
        row.counters.contains("e2e_seconds") ? row.counters["e2e_seconds"] : row.seconds;
    char text[64];
    if (counts_) {
      std::snprintf(text, sizeof text, "%.1f instructions per point",
                    row.counters["instructions_per_point"]);
    } else {
      std::snprintf(text, sizeof text, "%.3f ms", row.seconds * 1e3);
    }
    summary = text;
  }
  return summary;
}

void ResultsTable::print_counts() const {
  std::printf("%-24s %-7s %10s %14s %14s %10s %7s\n", "case", "layout", "points", "instr/point",
              "est. cycles/pt", "max err", "bound");
  for (const std::string& name : order_) {
    const Name n = split(name);
    const Row& row = rows_.at(name);
    if (row.counters.empty()) continue;
    const std::string label = n.family == "gpu" ? n.kernel : n.family + "/" + n.kernel;
    std::printf("%-24s %-7s %10s %14.2f %14.2f %s\n", label.c_str(), n.layout.c_str(),
                n.points.c_str(), row.counters.at("instructions_per_point"),
                row.counters.at("estimated_cycles_per_point"), error_columns(row.counters).c_str());
  }
  std::printf(
      "(instructions and estimated cycles per point of one run, counted by callgrind: the host's "
      "submission and wait, the driver and the JIT code on every thread; errors as in a timed "
      "run)\n");
}

void ResultsTable::print() const {
  if (counts_) {
    print_counts();
  } else {
    print_times();
  }
  for (const std::string& e : skipped_) std::printf("SKIPPED %s\n", e.c_str());
  for (const std::string& e : errors_) std::printf("FAILED %s\n", e.c_str());
  std::fflush(stdout);
}

void ResultsTable::print_times() const {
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
    std::printf("%-24s %-7s %10s %10.3f %10.3f %9.3f %8.2f %8s %s\n", label.c_str(),
                n.layout.c_str(), points.c_str(), row.seconds * 1e3, row.e2e_seconds * 1e3,
                row.counters.at("points_per_second") * 1e-9,
                row.counters.at("bytes_per_second") * 1e-9, pct,
                error_columns(row.counters).c_str());
  }
  std::printf(
      "(median ms: device time from timestamp queries, or submit to fence for point kernels at "
      "2^16 points or fewer and their gpu_submit floor; e2e: host submit to fence; GB/s read + "
      "written; %% copy: of the copy kernel of the same family, layout and points in this run; "
      "errors against the float64 oracle, in eps*(|v| + |t|), t the translation of mat4, or for "
      "record kernels in the unit "
      "`rotbench kernels` gives)\n");
}

}  // namespace rotbench
