#include "report/output.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <optional>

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

}  // namespace rotbench
