#include "output/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "rotbench_git_commit.hpp"
#include "vk/driver_process.hpp"

namespace rotbench {

namespace {

// FNV-1a, 64 bits: enough to tell two builds of the program apart.
std::uint64_t fnv1a(std::istream& in) {
  std::uint64_t h = 14695981039346656037ULL;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    h = (h ^ static_cast<unsigned char>(*it)) * 1099511628211ULL;
  }
  return h;
}

void write_all(int fd, const char* data, std::size_t size, const std::filesystem::path& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      throw Error(ExitCode::failure,
                  "cannot write '" + path.string() + "': " + std::strerror(errno));
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void sync(int fd, const std::filesystem::path& path) {
  if (::fsync(fd) != 0) {
    throw Error(ExitCode::failure, "cannot flush '" + path.string() + "': " + std::strerror(errno));
  }
}

nlohmann::json identity_json(const RunIdentity& id) {
  return {{"rotbench_journal", 1}, {"arguments", id.arguments}, {"build", id.build},
          {"device", id.device},   {"cases", id.cases},         {"started", id.started},
          {"context", id.context}};
}

std::string command_text(const std::vector<std::string>& arguments) {
  std::string text = "rotbench";
  for (const std::string& a : arguments) text += " " + a;
  return text;
}

}  // namespace

std::filesystem::path journal_path(const std::filesystem::path& results) {
  std::filesystem::path p = results;
  p += ".partial";
  return p;
}

std::string this_build() {
  std::ifstream program(self_command().back(), std::ios::binary);
  std::ostringstream text;
  text << ROTBENCH_GIT_COMMIT << " " << std::hex << fnv1a(program);
  return text.str();
}

Journal read_journal(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ExitCode::usage, "cannot read the journal '" + path.string() + "'");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Journal journal;
  std::size_t at = 0;
  bool first = true;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // cut by a kill while it was written
    nlohmann::json line;
    try {
      line = nlohmann::json::parse(text.substr(at, end - at));
    } catch (const nlohmann::json::exception&) {
      if (first) break;
      throw Error(ExitCode::usage, "the journal '" + path.string() + "' has a line that is not " +
                                       "JSON at byte " + std::to_string(at));
    }
    if (first) {
      if (!line.is_object() || !line.contains("rotbench_journal")) break;
      RunIdentity& id = journal.identity;
      id.arguments = line.value("arguments", std::vector<std::string>{});
      id.build = line.value("build", "");
      id.device = line.value("device", "");
      id.cases = line.value("cases", std::size_t{0});
      id.started = line.value("started", "");
      id.context = line.value("context", "");
      first = false;
    } else {
      journal.cases.push_back(
          {line.at("case").get<std::string>(), line.at("runs").get<std::string>()});
    }
    at = end + 1;
    journal.complete_bytes = at;
  }
  if (first) {
    throw Error(ExitCode::usage,
                "'" + path.string() + "' is not a rotbench journal (no identity line)");
  }
  return journal;
}

void check_same_run(const std::filesystem::path& path, const RunIdentity& journal,
                    const RunIdentity& now, bool check_device) {
  const std::string of = "--resume: '" + path.string() + "' is the journal of ";
  if (journal.arguments != now.arguments) {
    throw Error(ExitCode::usage, of + "another command (" + command_text(journal.arguments) + ")");
  }
  if (journal.build != now.build) {
    throw Error(ExitCode::usage,
                of + "another build (" + journal.build + "; this one is " + now.build + ")");
  }
  if (check_device && journal.device != now.device) {
    throw Error(ExitCode::usage, of + "a run on another device (" + journal.device + ")");
  }
}

JournalWriter::JournalWriter(std::filesystem::path path, const RunIdentity& identity)
    : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw Error(ExitCode::usage,
                "cannot write the journal '" + path_.string() + "': " + std::strerror(errno));
  }
  write_line(identity_json(identity).dump(), false);
}

JournalWriter::JournalWriter(std::filesystem::path path, const Journal& resumed)
    : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0 || ::ftruncate(fd_, static_cast<off_t>(resumed.complete_bytes)) != 0 ||
      ::lseek(fd_, 0, SEEK_END) < 0) {
    throw Error(ExitCode::usage,
                "cannot write the journal '" + path_.string() + "': " + std::strerror(errno));
  }
  sync(fd_, path_);
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalWriter::append(const JournalCase& c) {
  ++appended_;
  write_line(nlohmann::json{{"case", c.name}, {"runs", c.runs}}.dump(), appended_ == kill_at_);
}

void JournalWriter::write_line(const std::string& line, bool kill_halfway) {
  const std::string text = line + "\n";
  if (kill_halfway) {
    write_all(fd_, text.data(), text.size() / 2, path_);
    sync(fd_, path_);
    std::raise(SIGKILL);
  }
  write_all(fd_, text.data(), text.size(), path_);
  sync(fd_, path_);
}

}  // namespace rotbench
