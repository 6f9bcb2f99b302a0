#include "output/run_reporter.hpp"

#include <algorithm>
#include <cstdio>

#include "output/gb_json.hpp"
#include "output/interrupt.hpp"

namespace rotbench {

RunReporter::RunReporter(ResultsTable& table, Progress& progress, std::optional<JsonOutput> json)
    : table_(table), progress_(progress), json_(std::move(json)) {
  if (!json_ || !json_->resumed) return;
  // The journal's cases are in the table and the file; their progress lines were its run's.
  for (const JournalCase& c : json_->resumed->cases) {
    table_.add(parse_lenient("[" + c.runs + "]"));
    entries_[c.name] = c.runs;
    from_journal_.insert(c.name);
    journaled_.insert(c.name);
  }
  journal_ = std::make_unique<JournalWriter>(journal_path(json_->path), *json_->resumed);
  journal_->kill_during_append(json_->kill_during_append);
}

RunReporter::~RunReporter() = default;

bool RunReporter::ReportContext(const Context& context) {
  context_ = context_text(context);
  if (json_ && json_->journal && !journal_) {
    json_->identity.context = context_;
    journal_ = std::make_unique<JournalWriter>(journal_path(json_->path), json_->identity);
    journal_->kill_during_append(json_->kill_during_append);
  }
  return true;
}

// Google Benchmark reports a case with repetitions twice, its repetitions and then their
// aggregates, which it computes when at least two repetitions did not fail.
void RunReporter::ReportRuns(const std::vector<Run>& runs) {
  if (runs.empty()) return;
  const std::string text = runs_text(runs);
  const nlohmann::json entries = parse_lenient("[" + text + "]");
  const std::string name = case_of(entries.front());
  if (!pending_name_.empty() && pending_name_ != name) add_case(pending_name_, pending_text_);
  if (pending_name_ == name) {
    pending_text_ += ",\n" + text;
  } else {
    pending_name_ = name;
    pending_text_ = text;
  }
  const bool aggregates = std::any_of(runs.begin(), runs.end(),
                                      [](const Run& r) { return r.run_type == Run::RT_Aggregate; });
  const auto measured =
      std::count_if(runs.begin(), runs.end(), [](const Run& r) { return !r.error_occurred; });
  if (aggregates || measured < 2) {
    add_case(pending_name_, pending_text_);
    pending_name_.clear();
    pending_text_.clear();
  }
}

void RunReporter::add_case(const std::string& name, const std::string& text) {
  progress_.clear_running_line();
  const std::string summary = table_.add(parse_lenient("[" + text + "]"));
  progress_.finished(name, summary);
  entries_[name] = text;
  from_journal_.erase(name);
  if (!journal_) return;
  // An interrupt lands before or after the line, and says how many the journal keeps.
  const SignalsHeld held;
  journal_->append({name, text});
  journaled_.insert(name);
  interrupt_count(journaled_.size(), json_->identity.cases);
}

void RunReporter::Finalize() {
  if (!pending_name_.empty()) add_case(pending_name_, pending_text_);
  pending_name_.clear();
  progress_.clear_running_line();
  table_.print();
}

void RunReporter::write_json() const {
  if (!json_) return;
  std::string text = context_;
  if (const auto& resumed = json_->resumed) {
    text = with_context_entry(
        resumed->identity.context, "rotbench_resumed",
        std::to_string(from_journal_.size()) + " of " + std::to_string(resumed->identity.cases) +
            " cases from the journal of the run started " + resumed->identity.started);
  }
  // In the run's order; a copy kernel's case run again replaced the journal's.
  std::set<std::string> written;
  std::string body;
  const auto add = [&](const std::string& name) {
    const auto e = entries_.find(name);
    if (e == entries_.end() || !written.insert(name).second) return;
    body += (body.empty() ? "" : ",\n") + e->second;
  };
  for (const std::string& name : json_->case_order) add(name);
  for (const auto& [name, entry] : entries_) add(name);
  const std::string file = text + body + std::string(kJsonTail);
  if (json_->journal) {
    // The file and the journal's removal, or neither: an interrupt now would be too late.
    hold_signals_to_exit();
    write_output(json_->target, file);
    std::remove(journal_path(json_->path).c_str());
  } else {
    write_output(json_->target, file);  // a FIFO may wait for its reader: Ctrl-C still ends it
    hold_signals_to_exit();
  }
}

}  // namespace rotbench
