#include "output/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "rotbench_git_commit.hpp"
#include "vk/driver_process.hpp"

namespace rotbench {

namespace {

// FNV-1a, 64 bits: enough to tell two builds of the program apart, and any two journal lines
// that differ in one byte (each step is a bijection of the state, so a difference never fades).
constexpr std::uint64_t kFnvOffset = 14695981039346656037ULL;

std::uint64_t fnv1a(std::string_view bytes, std::uint64_t h = kFnvOffset) {
  for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return h;
}

std::uint64_t fnv1a(std::istream& in) {
  std::uint64_t h = kFnvOffset;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    h = fnv1a(std::string_view(chunk, static_cast<std::size_t>(in.gcount())), h);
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

constexpr int kFormatVersion = 2;

// Every line's first field, the checksum of what follows it: {"fnv1a":"<16 hex digits>",
constexpr std::string_view kChecksumField = R"({"fnv1a":")";
constexpr std::size_t kDigits = 16;
constexpr std::size_t kChecksumSize = kChecksumField.size() + kDigits + 2;  // and `",`

std::string digest(std::string_view bytes) {
  std::ostringstream text;
  text << std::hex << std::setw(kDigits) << std::setfill('0') << fnv1a(bytes);
  return text.str();
}

// A line: the payload's fields after the checksum of their text.
std::string checked_line(const nlohmann::ordered_json& payload) {
  const std::string fields = payload.dump().substr(1);  // without its '{'
  return std::string(kChecksumField) + digest(fields) + "\"," + fields;
}

bool has_checksum(std::string_view line) {
  return line.size() > kChecksumSize && line.starts_with(kChecksumField) &&
         line.substr(kChecksumSize - 2, 2) == "\",";
}

bool checksum_holds(std::string_view line) {
  return line.substr(kChecksumField.size(), kDigits) == digest(line.substr(kChecksumSize));
}

nlohmann::ordered_json identity_json(const RunIdentity& id) {
  return {{"rotbench_journal", kFormatVersion},
          {"arguments", id.arguments},
          {"build", id.build},
          {"device", id.device},
          {"cases", id.cases},
          {"started", id.started},
          {"context", id.context}};
}

constexpr const char* kNoChecksum = R"(has no checksum (a line begins {"fnv1a":"...",))";

// One line of a journal being read, for the messages that name it.
struct Line {
  const std::filesystem::path& path;
  std::size_t number;
  std::string_view text;
  [[noreturn]] void fail(const std::string& what) const {
    throw journal_line_error(path, number, what);
  }
};

// The line as JSON once its checksum holds; refused, naming what is wrong, otherwise.
nlohmann::json checked_fields(const Line& line) {
  if (!has_checksum(line.text)) line.fail(kNoChecksum);
  if (!checksum_holds(line.text)) line.fail("fails its checksum");
  nlohmann::json fields = nlohmann::json::parse(line.text, nullptr, false);
  if (!fields.is_object()) line.fail("is not a JSON object");
  return fields;
}

// Exactly the fields `keys` (and the checksum): a line of this format has no others.
void check_keys(const Line& line, const nlohmann::json& fields,
                std::initializer_list<std::string_view> keys) {
  for (const auto& [key, value] : fields.items()) {
    if (key != "fnv1a" && std::find(keys.begin(), keys.end(), key) == keys.end()) {
      line.fail("has a field \"" + key + "\" that no journal line has");
    }
  }
}

bool is_text(const nlohmann::json& v) { return v.is_string(); }
bool is_count(const nlohmann::json& v) { return v.is_number_unsigned(); }
bool is_words(const nlohmann::json& v) {
  return v.is_array() && std::all_of(v.begin(), v.end(), is_text);
}

// Field `key` of a line, refused unless `is` of it (`kind` says what it must be).
const nlohmann::json& field(const Line& line, const nlohmann::json& fields, const std::string& key,
                            bool (*is)(const nlohmann::json&), const std::string& kind) {
  const auto it = fields.find(key);
  if (it == fields.end()) line.fail("has no \"" + key + "\"");
  if (!is(*it)) line.fail("\"" + key + "\" is not " + kind);
  return *it;
}

std::string text_field(const Line& line, const nlohmann::json& fields, const std::string& key) {
  return field(line, fields, key, is_text, "a string").get<std::string>();
}

[[noreturn]] void refuse_version(const Line& line, const nlohmann::json& version) {
  line.fail("format version " + version.dump() + ", which this rotbench does not read (it " +
            "writes version " + std::to_string(kFormatVersion) + "): remove it to run afresh");
}

// A first line without a checksum: a journal of another format version, or none at all.
[[noreturn]] void refuse_unchecked_identity(const Line& line) {
  const nlohmann::json fields = nlohmann::json::parse(line.text, nullptr, false);
  if (!fields.is_object() || !fields.contains("rotbench_journal")) {
    throw Error(ExitCode::usage,
                "'" + line.path.string() + "' is not a rotbench journal (no identity line)");
  }
  if (fields["rotbench_journal"] != kFormatVersion)
    refuse_version(line, fields["rotbench_journal"]);
  line.fail(kNoChecksum);
}

RunIdentity read_identity(const Line& line) {
  if (!has_checksum(line.text)) refuse_unchecked_identity(line);
  const nlohmann::json fields = checked_fields(line);
  const auto version = fields.find("rotbench_journal");
  if (version == fields.end() || *version != kFormatVersion) {
    refuse_version(line, version == fields.end() ? nlohmann::json() : *version);
  }
  check_keys(line, fields,
             {"rotbench_journal", "arguments", "build", "device", "cases", "started", "context"});
  RunIdentity id;
  id.arguments = field(line, fields, "arguments", is_words, "a list of strings")
                     .get<std::vector<std::string>>();
  id.build = text_field(line, fields, "build");
  id.device = text_field(line, fields, "device");
  id.cases = field(line, fields, "cases", is_count, "a count").get<std::size_t>();
  id.started = text_field(line, fields, "started");
  id.context = text_field(line, fields, "context");
  return id;
}

JournalCase read_case(const Line& line) {
  const nlohmann::json fields = checked_fields(line);
  check_keys(line, fields, {"case", "runs"});
  return {text_field(line, fields, "case"), text_field(line, fields, "runs"), line.number};
}

// Text with no whole line that begins as every journal line does: a first line a kill cut.
bool cut_identity(std::string_view text) {
  return text.find('\n') == std::string_view::npos &&
         kChecksumField.starts_with(text.substr(0, kChecksumField.size()));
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

Error journal_line_error(const std::filesystem::path& path, std::size_t line,
                         const std::string& what) {
  return Error(ExitCode::usage,
               "the journal '" + path.string() + "' line " + std::to_string(line) + ": " + what);
}

std::optional<Journal> read_journal(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ExitCode::usage, "cannot read the journal '" + path.string() + "'");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (cut_identity(text)) return std::nullopt;  // also an empty one
  Journal journal;
  std::size_t at = 0;
  for (std::size_t number = 1; at < text.size(); ++number) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) {
      journal.torn_line = number;  // cut by a kill while it was written
      break;
    }
    const Line line{path, number, std::string_view(text).substr(at, end - at)};
    if (number == 1) {
      journal.identity = read_identity(line);
    } else {
      journal.cases.push_back(read_case(line));
    }
    at = end + 1;
    journal.complete_bytes = at;
  }
  if (journal.complete_bytes == 0) refuse_unchecked_identity({path, 1, text});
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
  write_line(checked_line(identity_json(identity)), false);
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
  write_line(checked_line({{"case", c.name}, {"runs", c.runs}}), appended_ == kill_at_);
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
