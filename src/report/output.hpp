// Where an output goes, and how it is written there, for every file a rotbench program writes.
//
// A regular file or a path that does not exist yet (the symlinks it names followed, so a link
// stays a link) is written through PATH.tmp beside it, fsync'd and renamed over it, keeping an
// existing file's mode and owner: readers see the old file or the new one, never half of one.
// Anything else is a stream and is opened and written in place, once: a character or block
// device (/dev/null, /dev/full), a FIFO, a UNIX socket, `-` (standard output) and the
// descriptors /dev/stdout, /dev/stderr, /dev/fd/N and /proc/self/fd/N, or a symlink to any of
// them. A stream is never replaced, so a run can write into `jq`, `tee` or `>(...)`.
//
// One run per output at a time: OutputLock is a flock(2) on a file or folder, taken before any
// device work and released by the kernel when its process ends, however it ends.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace rotbench {

struct OutputTarget {
  std::filesystem::path given;  // as the command line names it
  std::filesystem::path path;   // a file: the file the symlinks lead to; a stream: what to open
  bool stream = false;          // written in place (see above) rather than renamed over
  int fd = -1;                  // a stream that is one of this process's descriptors (-: 1)
};

// Where `given` leads; `flag` names it in errors ("--json"). Throws Error(usage) for a folder
// ("'X' is a folder, not a file"), a descriptor this process does not have, or a target this
// user cannot write (a file: its PATH.tmp cannot be made).
OutputTarget output_target(const std::filesystem::path& given, const std::string& flag);

// Writes `text` to the target as described above; Error(failure), "cannot write 'X': why", on
// any failure (a full disk, /dev/full, a reader that went away), an existing file left as it was
// and no PATH.tmp behind.
void write_output(const OutputTarget& target, std::string_view text);
// The same for a path that is classified here (a folder is an error).
void write_output(const std::filesystem::path& path, std::string_view text);

// When the output is standard output: the process's stdout becomes its stderr, so that tables
// and messages printed with printf stay out of the data, and `-` (or /dev/stdout) writes to the
// original stdout. Call once, in the process that writes the output.
void route_stdout_to_stderr();

// An exclusive flock on `path` (a file, made empty if missing, and removed at the end if it is
// still empty; or a folder). Throws one-line
// Error(usage) "WHAT is being written by another run (pid N, COMMAND): ..." when another process
// holds it. A lock this same process already holds (inherited across exec) is accepted, and with
// `parent_holds_it` one its parent holds: a run that its parent re-executes under callgrind
// (`--count-instructions`), which keeps the lock for it. The lock is close-on-exec: a child the
// run starts (a driver's `devices --json`, dpkg-query) must not hold it when the run is killed,
// or the next run is refused while the orphan lives on. keep_locks_across_exec() makes every held
// lock survive an exec of this same process (the run going on in a driver's own process).
class OutputLock {
 public:
  OutputLock() = default;
  OutputLock(const std::filesystem::path& path, const std::string& what,
             bool parent_holds_it = false);
  ~OutputLock();
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&& other) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  void release();

  std::filesystem::path path_;
  int fd_ = -1;
  bool file_ = false;  // a file, not a folder: removed if the lock ends with it empty
};

// Clears close-on-exec on every OutputLock this process holds: call just before it execs itself.
void keep_locks_across_exec();

}  // namespace rotbench
