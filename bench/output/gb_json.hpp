// Google Benchmark's own JSON, as its JSONReporter writes it, for one case at a time: rotbench
// writes --json itself (journal.hpp) so that each finished case can be kept as it finishes.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

namespace rotbench {

// The head of the JSON file: `{ "context": {...}, "benchmarks": [` and a newline.
std::string context_text(const benchmark::BenchmarkReporter::Context& context);

// `head` (context_text's) with one more entry in its context, where that text has the shape
// Google Benchmark's JSONReporter gives it; unchanged otherwise.
std::string with_context_entry(const std::string& head, const std::string& key,
                               const std::string& value);

// What closes the file after its entries.
inline constexpr std::string_view kJsonTail = "\n  ]\n}\n";

// The entries of `runs`, as they stand in the file's "benchmarks" list (no brackets).
std::string runs_text(const std::vector<benchmark::BenchmarkReporter::Run>& runs);

// Google Benchmark writes NaN and Infinity bare, which strict JSON has not: they are read as
// null here (the table shows no such values; the file keeps them as written).
nlohmann::json parse_lenient(std::string_view text);

// A run's case: its run_name without Google Benchmark's /manual_time or /real_time suffix.
std::string case_of(const nlohmann::json& run);

}  // namespace rotbench
