#include "output/journal_check.hpp"

#include <map>
#include <set>
#include <string_view>

#include <nlohmann/json.hpp>

#include "output/gb_json.hpp"

namespace rotbench {
namespace {

// Google Benchmark's default statistics, in the order it reports them: rotbench registers no
// others (suite/registration.cpp), so every case with two measured repetitions has these.
const std::vector<std::string> kStatistics{"mean", "median", "stddev", "cv"};

// The fields a run has in every Google Benchmark file.
constexpr std::string_view kRequired[] = {"name",       "run_name",  "run_type", "repetitions",
                                          "iterations", "real_time", "cpu_time", "time_unit"};

// What Google Benchmark writes for field `key`; every field not named here is a counter.
std::string_view kind_of(const std::string& key) {
  static const std::set<std::string_view> texts{"name",           "run_name",       "run_type",
                                                "aggregate_name", "aggregate_unit", "time_unit",
                                                "label",          "error_message",  "skip_message"};
  static const std::set<std::string_view> flags{"error_occurred", "skipped"};
  static const std::set<std::string_view> counts{"family_index", "per_family_instance_index",
                                                 "repetitions",  "repetition_index",
                                                 "threads",      "iterations"};
  if (texts.contains(key)) return "a string";
  if (flags.contains(key)) return "true or false";
  if (counts.contains(key)) return "a count";
  return "a number";
}

bool is_kind(const nlohmann::json& v, std::string_view kind) {
  if (kind == "a string") return v.is_string();
  if (kind == "true or false") return v.is_boolean();
  if (kind == "a count") return v.is_number_unsigned();
  return v.is_number() || v.is_null();  // a bare NaN or Infinity reads as null (gb_json.hpp)
}

// The value of Google Benchmark flag `name` as the last one given sets it: a bool flag given
// bare is true, and false only as 0, f, n, false, no or off (its IsTruthyFlagValue).
bool flag_on(const std::vector<std::string>& args, const std::string& name) {
  bool on = false;
  for (const std::string& a : args) {
    if (a == name) on = true;
    if (!a.starts_with(name + "=")) continue;
    std::string value = a.substr(name.size() + 1);
    for (char& c : value) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    on = !(value == "0" || value == "f" || value == "n" || value == "false" || value == "no" ||
           value == "off");
  }
  return on;
}

[[noreturn]] void fail(const std::filesystem::path& path, std::size_t line,
                       const std::string& what) {
  throw journal_line_error(path, line, what);
}

// The context's top-level keys and the JSON type of each, but the test hooks': they come from
// each process's environment (suite/context.cpp), not from the command.
std::map<std::string, std::string> context_keys(const nlohmann::json& head) {
  std::map<std::string, std::string> keys;
  for (const auto& [key, value] : head["context"].items()) {
    if (key != "rotbench_test_hooks") keys[key] = value.type_name();
  }
  return keys;
}

// The journal's head must be one with_context_entry can add rotbench_resumed to, JSON that opens
// an empty "benchmarks" list, with the context keys this run writes, each of the same type.
void check_context(const std::filesystem::path& path, const std::string& head,
                   const std::string& own) {
  const auto parse = [](const std::string& text) {
    try {
      return parse_lenient(text + "]}");
    } catch (const nlohmann::json::exception&) {
      return nlohmann::json();
    }
  };
  const nlohmann::json got = parse(head);
  const bool shaped = with_context_entry(head, "k", "v") != head && got.is_object() &&
                      got.size() == 2 && got.contains("context") && got["context"].is_object() &&
                      got.contains("benchmarks") && got["benchmarks"] == nlohmann::json::array();
  if (!shaped) fail(path, 1, "its context is not the head of a results file");
  const auto want = context_keys(parse(own));
  const auto have = context_keys(got);
  for (const auto& [key, type] : want) {
    const auto it = have.find(key);
    if (it == have.end()) fail(path, 1, "its context has no \"" + key + "\"");
    if (it->second != type) {
      std::string what = "its context's \"" + key + "\" is not a ";
      fail(path, 1, what += type);
    }
  }
  for (const auto& [key, type] : have) {
    if (!want.contains(key)) fail(path, 1, "its context has \"" + key + "\", which no run has");
  }
}

// One run (an entry of the "benchmarks" list) of case `name`: its fields of Google Benchmark's
// types, named for the case.
void check_run(const std::filesystem::path& path, const JournalCase& c, const nlohmann::json& run,
               long repetitions) {
  const auto bad = [&](const std::string& what) { fail(path, c.line, "'" + c.name + "' " + what); };
  if (!run.is_object()) bad("has a run that is not a JSON object");
  for (const std::string_view key : kRequired) {
    if (!run.contains(key)) bad("has a run without \"" + std::string(key) + "\"");
  }
  for (const auto& [key, value] : run.items()) {
    const std::string_view kind = kind_of(key);
    if (!is_kind(value, kind)) {
      bad("has a run whose \"" + key + "\" is " + value.dump() + ", not " + std::string(kind));
    }
  }
  if (case_of(run) != c.name) bad("has a run of '" + case_of(run) + "'");
  const bool aggregate = run["run_type"] == "aggregate";
  if (!aggregate && run["run_type"] != "iteration")
    bad("has a run of type " + run["run_type"].dump());
  const std::string name = run["run_name"].get<std::string>() +
                           (aggregate ? "_" + run.value("aggregate_name", std::string()) : "");
  if (run["name"] != name) bad("has a run named " + run["name"].dump() + ", not \"" + name + "\"");
  if (run["repetitions"] != repetitions) {
    bad("has a run of " + run["repetitions"].dump() + " repetitions; the command asks for " +
        std::to_string(repetitions));
  }
}

// A case's runs as an uninterrupted run reports them: each repetition once, then the aggregates
// Google Benchmark computes when at least two repetitions were measured.
void check_case(const std::filesystem::path& path, const JournalCase& c, const RunShape& run) {
  const auto bad = [&](const std::string& what) { fail(path, c.line, "'" + c.name + "' " + what); };
  nlohmann::json runs;
  try {
    runs = parse_lenient("[" + c.runs + "]");
  } catch (const nlohmann::json::exception&) {
    bad("has runs that are not a JSON list's entries");
  }
  if (runs.empty()) bad("has no runs");
  std::set<long> repetitions;
  std::vector<std::string> aggregates;
  long measured = 0;
  for (const nlohmann::json& r : runs) {
    check_run(path, c, r, run.repetitions);
    if (r["run_type"] == "aggregate") {
      aggregates.push_back(r.value("aggregate_name", std::string()));
      continue;
    }
    const long index = r.value("repetition_index", -1L);
    if (!aggregates.empty()) bad("has a repetition after its aggregates");
    if (index < 0 || index >= run.repetitions || !repetitions.insert(index).second) {
      bad("has repetition " + std::to_string(index) + " twice or out of its range");
    }
    if (!r.value("error_occurred", false) && !r.value("skipped", false)) ++measured;
  }
  const std::size_t want = run.aggregates_only ? 0 : static_cast<std::size_t>(run.repetitions);
  if (repetitions.size() != want) {
    bad("has " + std::to_string(repetitions.size()) + " repetitions; the command asks for " +
        std::to_string(want));
  }
  const bool computed = run.aggregates_only || measured >= 2;
  if (aggregates != (computed ? kStatistics : std::vector<std::string>{})) {
    bad("has other aggregates than Google Benchmark computes for its repetitions");
  }
}

}  // namespace

RunShape run_shape(std::vector<std::string> cases, const std::vector<std::string>& benchmark_args,
                   std::string context) {
  RunShape shape{std::move(cases), 1, false, std::move(context)};
  const std::string key = "--benchmark_repetitions=";
  for (const std::string& a : benchmark_args) {
    if (a.starts_with(key)) shape.repetitions = std::stol(a.substr(key.size()));
  }
  shape.aggregates_only = flag_on(benchmark_args, "--benchmark_report_aggregates_only") ||
                          flag_on(benchmark_args, "--benchmark_display_aggregates_only");
  return shape;
}

void check_journal(const std::filesystem::path& path, const Journal& journal, const RunShape& run) {
  check_context(path, journal.identity.context, run.context);
  if (journal.identity.cases != run.cases.size()) {
    fail(path, 1,
         "its run has " + std::to_string(journal.identity.cases) + " cases; this one has " +
             std::to_string(run.cases.size()));
  }
  const std::set<std::string> planned(run.cases.begin(), run.cases.end());
  std::map<std::string, std::size_t> seen;
  for (const JournalCase& c : journal.cases) {
    if (!planned.contains(c.name)) fail(path, c.line, "'" + c.name + "' is not a case of this run");
    if (const auto [it, fresh] = seen.emplace(c.name, c.line); !fresh) {
      fail(path, c.line, "'" + c.name + "' is already on line " + std::to_string(it->second));
    }
    check_case(path, c, run);
  }
}

}  // namespace rotbench
