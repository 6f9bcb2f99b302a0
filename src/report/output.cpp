#include "report/output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "common/error.hpp"

namespace rotbench {

namespace {

int g_stdout = STDOUT_FILENO;  // where `-` writes (route_stdout_to_stderr moves it)

std::string why(int error) { return std::strerror(error); }

Error cannot_write(const std::filesystem::path& path, int error, ExitCode code) {
  return Error(code, "cannot write '" + path.string() + "': " + why(error));
}

// The descriptor a path names when it is one of this process's: /dev/stdout, /dev/fd/N, ...
std::optional<int> descriptor_of(const std::filesystem::path& path) {
  const std::string p = path.string();
  if (p == "/dev/stdin") return 0;
  if (p == "/dev/stdout") return 1;
  if (p == "/dev/stderr") return 2;
  for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/", "/proc/thread-self/fd/"}) {
    if (!p.starts_with(prefix)) continue;
    const std::string n = p.substr(prefix.size());
    if (n.empty() || n.size() > 9 || n.find_first_not_of("0123456789") != std::string::npos) {
      return std::nullopt;
    }
    return std::stoi(n);
  }
  return std::nullopt;
}

void write_all(int fd, std::string_view text, const std::filesystem::path& path) {
  const char* data = text.data();
  std::size_t size = text.size();
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw cannot_write(path, errno, ExitCode::failure);
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

// A stream, in place: its descriptor, a UNIX socket connected to, or the node opened.
void write_stream(const OutputTarget& target, std::string_view text) {
  // A reader that went away is an error to report, not a signal that kills the run silently.
  struct sigaction ignore {
  }, old{};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &old);
  int fd = -1;
  bool own = true;
  if (target.fd >= 0) {
    fd = target.fd == STDOUT_FILENO ? g_stdout : target.fd;
    own = false;
  } else {
    struct stat st {};
    if (::stat(target.path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) {
      fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      sockaddr_un address{};
      address.sun_family = AF_UNIX;
      std::strncpy(address.sun_path, target.path.c_str(), sizeof address.sun_path - 1);
      if (fd >= 0 &&
          ::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
        const int error = errno;
        ::close(fd);
        ::sigaction(SIGPIPE, &old, nullptr);
        throw cannot_write(target.given, error, ExitCode::failure);
      }
    } else {
      fd = ::open(target.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    }
  }
  try {
    if (fd < 0) throw cannot_write(target.given, errno, ExitCode::failure);
    write_all(fd, text, target.given);
  } catch (...) {
    if (own && fd >= 0) ::close(fd);
    ::sigaction(SIGPIPE, &old, nullptr);
    throw;
  }
  if (own && ::close(fd) != 0) {
    const int error = errno;
    ::sigaction(SIGPIPE, &old, nullptr);
    throw cannot_write(target.given, error, ExitCode::failure);
  }
  ::sigaction(SIGPIPE, &old, nullptr);
}

std::filesystem::path tmp_of(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  return tmp;
}

// A file: PATH.tmp with the existing file's mode and owner, fsync'd, renamed over PATH.
void write_file(const std::filesystem::path& path, std::string_view text) {
  const std::filesystem::path tmp = tmp_of(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw cannot_write(tmp, errno, ExitCode::failure);
  try {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) {
      // As cp and tee keep them, writing into the file: the owner where this user may give it
      // (root may; others keep their own), then the mode (a chown clears set-id bits).
      if (::fchown(fd, st.st_uid, st.st_gid) != 0)
        (void)::fchown(fd, static_cast<uid_t>(-1), st.st_gid);
      if (::fchmod(fd, st.st_mode & 07777) != 0) throw cannot_write(tmp, errno, ExitCode::failure);
    }
    write_all(fd, text, tmp);
    if (::fsync(fd) != 0) throw cannot_write(tmp, errno, ExitCode::failure);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());  // a full disk: nothing half-written is left behind
    throw;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    throw cannot_write(path, error, ExitCode::failure);
  }
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  if (const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

// The process holding a flock on the file `fd` is open on, from /proc/locks: "pid N (COMMAND)".
std::string holder_of(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return "";
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    std::istringstream words(line);
    std::string word, kind, pid, device;
    words >> word >> kind;
    if (kind == "->") continue;  // a process waiting for the lock, not holding it
    words >> word >> word >> pid >> device;
    const std::size_t colon = device.rfind(':');
    if (kind != "FLOCK" || colon == std::string::npos ||
        device.substr(colon + 1) != std::to_string(st.st_ino)) {
      continue;
    }
    // Its command from the program on: a driver's own process runs under that driver's loader.
    std::ifstream cmdline("/proc/" + pid + "/cmdline", std::ios::binary);
    std::vector<std::string> args;
    for (std::string a; std::getline(cmdline, a, '\0');) args.push_back(a);
    std::size_t from = 0;
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (std::filesystem::path(args[i]).filename().string().starts_with("rotbench")) {
        from = i;
        break;
      }
    }
    std::string command;
    for (std::size_t i = from; i < args.size(); ++i)
      command += (command.empty() ? "" : " ") + args[i];
    if (command.size() > 200) command = command.substr(0, 197) + "...";
    return "pid " + pid + (command.empty() ? "" : ": " + command);
  }
  return "";
}

// Whether process `pid` holds the flock on fd (a lock inherited across exec: the same pid).
bool held_by(int fd, ::pid_t pid) {
  const std::string holder = holder_of(fd);
  const std::string who = "pid " + std::to_string(pid);
  return holder == who || holder.starts_with(who + ":");
}

// The descriptors of the locks this process holds.
std::set<int>& held_locks() {
  static std::set<int> fds;
  return fds;
}

}  // namespace

OutputTarget output_target(const std::filesystem::path& given, const std::string& flag) {
  OutputTarget target{given, given, false, -1};
  const auto refuse = [&](const std::string& problem) {
    return Error(ExitCode::usage, flag + " '" + given.string() + "' " + problem);
  };
  if (given == "-") {
    target.stream = true;
    target.fd = STDOUT_FILENO;
    return target;
  }
  std::filesystem::path p = given;
  for (int hops = 0; hops < 40; ++hops) {
    if (const std::optional<int> fd = descriptor_of(p)) {
      if (::fcntl(*fd, F_GETFL) < 0) {
        throw refuse("names descriptor " + std::to_string(*fd) +
                     ", which this process has not "
                     "open");
      }
      target.stream = true;
      target.fd = *fd;
      return target;
    }
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) break;  // a new file (also where a dangling link points)
    if (!S_ISLNK(st.st_mode)) {
      if (S_ISDIR(st.st_mode)) throw refuse("is a folder, not a file");
      if (!S_ISREG(st.st_mode)) {
        target.stream = true;
        target.path = p;
        if (::access(p.c_str(), W_OK) != 0) throw refuse("cannot be written: " + why(errno));
        return target;
      }
      break;
    }
    std::error_code ec;
    const std::filesystem::path to = std::filesystem::read_symlink(p, ec);
    if (ec) break;
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  target.path = p;
  // The file is written through PATH.tmp beside it: that is what must be possible.
  const std::filesystem::path tmp = tmp_of(p);
  const bool existed = std::filesystem::exists(std::filesystem::symlink_status(tmp));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0)
    throw Error(ExitCode::usage,
                "cannot write " + flag + " '" + given.string() + "': " + why(errno));
  ::close(fd);
  if (!existed) ::unlink(tmp.c_str());
  return target;
}

void write_output(const OutputTarget& target, std::string_view text) {
  if (target.stream) {
    write_stream(target, text);
  } else {
    write_file(target.path, text);
  }
}

void write_output(const std::filesystem::path& path, std::string_view text) {
  write_output(output_target(path, "output"), text);
}

void route_stdout_to_stderr() {
  if (g_stdout != STDOUT_FILENO) return;
  std::fflush(stdout);
  const int kept = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
  if (kept < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
    throw Error(ExitCode::failure, "cannot move standard output aside: " + why(errno));
  }
  g_stdout = kept;
}

OutputLock::OutputLock(const std::filesystem::path& path, const std::string& what,
                       bool parent_holds_it)
    : path_(path) {
  for (int attempt = 0; attempt < 10; ++attempt) {
    struct stat st {};
    const bool folder = ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
    file_ = !folder;
    fd_ = folder ? ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)
                 : ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && !folder && errno == EEXIST) {
      // A flock needs no more, even on another's file.
      fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    }
    if (fd_ < 0) {
      throw Error(ExitCode::usage,
                  "cannot lock " + what + " ('" + path.string() + "'): " + why(errno));
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      // Its own, from before an exec; or its parent's, which waits for this process.
      if (error == EWOULDBLOCK &&
          (held_by(fd_, ::getpid()) || (parent_holds_it && held_by(fd_, ::getppid())))) {
        held_locks().insert(fd_);
        return;
      }
      const std::string holder = error == EWOULDBLOCK ? holder_of(fd_) : "";
      ::close(fd_);
      fd_ = -1;
      if (error != EWOULDBLOCK) {
        throw Error(ExitCode::usage,
                    "cannot lock " + what + " ('" + path.string() + "'): " + why(error));
      }
      throw Error(ExitCode::usage, what + " is being written by another run (" +
                                       (holder.empty() ? "its process unknown" : holder) +
                                       "): wait for it to finish, or write elsewhere");
    }
    // The path may have been removed, or replaced, between the open and the lock: lock again.
    struct stat locked {
    }, now{};
    if (::fstat(fd_, &locked) == 0 && ::stat(path.c_str(), &now) == 0 &&
        locked.st_ino == now.st_ino && locked.st_dev == now.st_dev) {
      held_locks().insert(fd_);
      return;
    }
    ::close(fd_);
    fd_ = -1;
  }
  throw Error(ExitCode::usage,
              "cannot lock " + what + " ('" + path.string() + "'): it keeps changing");
}

OutputLock::~OutputLock() { release(); }

OutputLock::OutputLock(OutputLock&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_), file_(other.file_) {
  other.fd_ = -1;
}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    release();
    path_ = std::move(other.path_);
    fd_ = other.fd_;
    file_ = other.file_;
    other.fd_ = -1;
  }
  return *this;
}

void OutputLock::release() {
  if (fd_ < 0) return;
  struct stat st {
  }, now{};
  // A lock file nothing wrote into (a run refused before its first case, or one killed so).
  if (file_ && ::fstat(fd_, &st) == 0 && st.st_size == 0 && ::stat(path_.c_str(), &now) == 0 &&
      now.st_ino == st.st_ino) {
    ::unlink(path_.c_str());
  }
  held_locks().erase(fd_);
  ::close(fd_);
  fd_ = -1;
}

void keep_locks_across_exec() {
  for (const int fd : held_locks()) {
    const int flags = ::fcntl(fd, F_GETFD);
    if (flags >= 0) ::fcntl(fd, F_SETFD, flags & ~FD_CLOEXEC);
  }
}

}  // namespace rotbench
