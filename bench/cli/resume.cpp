#include "cli/resume.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "cli/identity.hpp"
#include "common/error.hpp"
#include "output/interrupt.hpp"
#include "suite/instruction_count.hpp"

namespace rotbench {
namespace {

// The journal --resume goes on with. One that keeps no identity line is that of a run killed
// before its first line was whole (the lock makes an empty one): every case runs, as `note` says.
// A last line cut by a kill is dropped, as `note` says: its case runs again.
std::optional<Journal> resumed_journal(const std::filesystem::path& journal, std::string& note) {
  std::optional<Journal> kept = read_journal(journal);
  const std::string of = "--resume: the journal '" + journal.string() + "' ";
  std::error_code ec;
  if (!kept) {
    const bool empty = std::filesystem::file_size(journal, ec) == 0 && !ec;
    note = of + (empty ? "is empty" : "ends inside its identity line") +
           ": its run was killed before its first line was whole, so every case runs";
  } else if (kept->torn_line > 0) {
    note = of + "line " + std::to_string(kept->torn_line) +
           " was cut by a kill during its write: dropped, its case runs again";
  }
  return kept;
}

// FILE's journal: the one to go on with under --resume, else refused when it keeps cases.
void open_journal(JsonOutput& out, const RunRequest& r, OutputLock& lock) {
  const std::filesystem::path journal = journal_path(out.path);
  std::error_code ec;
  const bool exists = std::filesystem::exists(journal, ec);
  lock = OutputLock(journal, "--json '" + r.json + "'", counting_instructions());
  if (r.resume) {
    if (!exists) {
      throw Error(ExitCode::usage, "--resume: there is no journal '" + journal.string() +
                                       "' (no run with this --json was interrupted)");
    }
    out.resumed = resumed_journal(journal, out.note);
    if (out.resumed) check_same_run(journal, out.resumed->identity, out.identity, false);
  } else if (const std::optional<Journal> kept = read_journal(journal);
             kept && !kept->cases.empty()) {
    throw Error(ExitCode::usage,
                "'" + journal.string() + "' keeps the finished cases of an " +
                    "interrupted run: add --resume to go on with it, or remove it");
  }  // a journal of a run killed before its first case finished keeps nothing: overwritten
}

}  // namespace

std::optional<JsonOutput> json_output(const RunRequest& r, OutputLock& lock) {
  if (r.json.empty()) {
    if (r.resume) {
      throw Error(ExitCode::usage,
                  "--resume goes on with the run that --json FILE names: give the same --json");
    }
    return std::nullopt;
  }
  JsonOutput out;
  out.target = output_target(r.json, "--json");
  out.path = out.target.path;
  out.identity = run_identity(r.argv);
  if (const char* k = std::getenv("ROTBENCH_TEST_KILL_DURING_JOURNAL")) {
    out.kill_during_append = std::stoul(k);  // test hook: tests/cli/test_interrupt.py
  }
  if (out.target.stream) {
    out.journal = false;
    if (r.resume) {
      throw Error(ExitCode::usage, "--resume: --json '" + r.json +
                                       "' is not a file (a device, FIFO, socket or standard "
                                       "output): such a run keeps no journal to resume");
    }
    return out;
  }
  open_journal(out, r, lock);
  return out;
}

void handle_interrupts(const std::optional<JsonOutput>& json,
                       const std::vector<std::string>& argv) {
  if (!json) {
    on_interrupt_say("no case is kept without --json FILE");
    return;
  }
  if (!json->journal) {
    on_interrupt_say("--json '" + json->target.given.string() +
                     "' is not a file, so no journal keeps the finished cases: run again "
                     "to measure them");
    return;
  }
  std::vector<std::string> resume = argv;
  if (std::find(resume.begin(), resume.end(), "--resume") == resume.end()) {
    resume.emplace_back("--resume");
  }
  on_interrupt_resume(journal_path(json->path).string(), shell_command(resume));
  interrupt_count(json->resumed ? json->resumed->cases.size() : 0, 0);
}

void check_resumed_device(const JsonOutput& json, const vk::DeviceInfo& device) {
  if (!json.resumed) return;
  check_same_run(journal_path(json.target.given), json.resumed->identity,
                 on_device(json.identity, device), true);
}

}  // namespace rotbench
