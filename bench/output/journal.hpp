// The journal of a run with --json FILE: FILE.partial, one JSON line per finished case, written
// and fsync'd as each case finishes, so that an interrupted run keeps what it finished and
// `rotbench run ... --resume` runs only the rest. When the run completes, FILE is written from the
// journal and this run's cases at once (FILE.tmp renamed over FILE: report/output.hpp) and the
// journal removed. Only a FILE that is a file has one: a device, FIFO, socket or standard output
// is written in place when the run completes, and such a run cannot be resumed. The journal is
// also the run's lock (OutputLock): one run per FILE at a time.
//
// Its first line says whose it is: {"rotbench_journal": 2, "arguments": [...], "build": ...,
// "device": ..., "cases": N, "started": ..., "context": ...}; each further line {"case": NAME,
// "runs": TEXT}, TEXT the case's entries exactly as they stand in FILE's "benchmarks" list
// (gb_json.hpp). Every line begins with a checksum of the rest of it, as a write-ahead log's
// records do: {"fnv1a":"<16 hex digits>", then the payload's fields, the digest the 64-bit FNV-1a
// of the line's bytes after that field's comma (without the newline). FNV-1a tells apart any two
// lines that differ in one byte, so an edited or damaged line is refused rather than trusted; a
// last line without its newline is one a kill cut while it was written, and is dropped.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace rotbench {

// What a journal must match to be resumed: the same command, the same build, the same device.
struct RunIdentity {
  std::vector<std::string> arguments;  // after `rotbench`, without --resume
  std::string build;                   // the commit and a hash of the program file
  std::string device;                  // name and driver
  std::size_t cases = 0;               // cases the run has
  std::string started;                 // when its first process started (UTC)
  std::string context;                 // the JSON file's head, as its first process wrote it
};

struct JournalCase {
  std::string name;
  std::string runs;      // JSON text of the case's entries
  std::size_t line = 0;  // the journal line it was read from, for messages (1 is the identity)
};

struct Journal {
  RunIdentity identity;
  std::vector<JournalCase> cases;
  std::size_t complete_bytes = 0;  // the length of its complete lines (a kill can cut the last)
  std::size_t torn_line = 0;       // the number of a last line a kill cut, dropped; 0 if none
};

// FILE.partial.
std::filesystem::path journal_path(const std::filesystem::path& results);

// This program's build: ROTBENCH_GIT_COMMIT and a hash of the program file itself.
std::string this_build();

// Reads a journal; one-line Error (usage), naming the line, when it is not one of this format
// version or a line fails its checksum or holds other fields or types than rotbench writes. An
// incomplete last line (a kill during its write) is left out of it (Journal::torn_line). None
// when it keeps no identity line: empty, or cut inside its first line by a kill.
std::optional<Journal> read_journal(const std::filesystem::path& path);

// The one-line Error (usage) for line `line` of the journal `path`: "... line N: what".
Error journal_line_error(const std::filesystem::path& path, std::size_t line,
                         const std::string& what);

// Throws a one-line Error (usage) naming what differs when `journal` is not this run's.
void check_same_run(const std::filesystem::path& path, const RunIdentity& journal,
                    const RunIdentity& now, bool check_device);

// Appends to a journal, each line flushed to the disk before append() returns.
class JournalWriter {
 public:
  // A new journal (its identity the first line), or an existing one cut to its complete lines.
  JournalWriter(std::filesystem::path path, const RunIdentity& identity);
  JournalWriter(std::filesystem::path path, const Journal& resumed);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  void append(const JournalCase& c);
  // Test hook: the k-th append (1-based) writes half its line and kills this process.
  void kill_during_append(std::size_t k) { kill_at_ = k; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_line(const std::string& line, bool kill_halfway);

  std::filesystem::path path_;
  int fd_ = -1;
  std::size_t appended_ = 0;
  std::size_t kill_at_ = 0;
};

}  // namespace rotbench
