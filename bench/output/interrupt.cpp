#include "output/interrupt.hpp"

#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <ctime>

namespace rotbench {

namespace {

// The line's parts, written before the handlers can run and changed only with the signals held.
char g_head[4096];       // "rotbench: interrupted: the journal 'J' keeps " or the whole reason
char g_tail[8192];       // " cases; resume with: ..."
bool g_counted = false;  // the count goes between head and tail
volatile std::size_t g_kept = 0;
volatile std::size_t g_total = 0;
bool g_terminal = false;

std::size_t put(char* line, std::size_t at, std::size_t size, const char* text) {
  while (*text != '\0' && at + 1 < size) line[at++] = *text++;
  return at;
}

std::size_t put_number(char* line, std::size_t at, std::size_t size, std::size_t n) {
  char digits[24];
  std::size_t k = 0;
  do {
    digits[k++] = static_cast<char>('0' + n % 10);
    n /= 10;
  } while (n > 0);
  while (k > 0 && at + 1 < size) line[at++] = digits[--k];
  return at;
}

// A signal is handled in whichever thread the kernel picks (the drivers have threads of their
// own): the handler says it is stopping, then waits for the thread that holds the signals to
// finish its journal line. A thread that would begin one after that waits for the exit instead.
std::atomic<int> g_busy{0};
std::atomic<bool> g_stopping{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);
thread_local int t_depth = 0;  // SignalsHeld scopes of this thread, one inside another

extern "C" void on_signal(int signal) {
  g_stopping = true;
  while (g_busy > 0) {
    const timespec pause{0, 1000000};
    ::nanosleep(&pause, nullptr);
  }
  char line[sizeof g_head + sizeof g_tail + 64];
  std::size_t at = put(line, 0, sizeof line, g_terminal ? "\r\033[K" : "");
  at = put(line, at, sizeof line, g_head);
  if (g_counted) {
    at = put_number(line, at, sizeof line, g_kept);
    if (g_total > 0) {
      at = put(line, at, sizeof line, " of ");
      at = put_number(line, at, sizeof line, g_total);
    }
    at = put(line, at, sizeof line, g_total == 1 ? " case" : " cases");
    at = put(line, at, sizeof line, g_tail);
  }
  line[at++] = '\n';
  const ssize_t written = ::write(STDERR_FILENO, line, at);  // nothing to do if it fails
  static_cast<void>(written);
  ::_exit(128 + signal);
}

sigset_t interrupts() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

void copy(char* to, std::size_t size, const std::string& text) {
  std::strncpy(to, text.c_str(), size - 1);
  to[size - 1] = '\0';
}

void install(const std::string& head, bool counted, const std::string& tail) {
  const SignalsHeld held;
  copy(g_head, sizeof g_head, head);
  copy(g_tail, sizeof g_tail, tail);
  g_counted = counted;
  g_terminal = ::isatty(STDERR_FILENO) == 1;
  struct sigaction action {};
  action.sa_handler = on_signal;
  action.sa_mask = interrupts();
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

}  // namespace

std::string shell_command(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) {
    if (!line.empty()) line += ' ';
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyz"
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                         "_-+=/.,:@%^") == std::string::npos;
    if (plain) {
      line += a;
      continue;
    }
    line += '\'';
    for (const char c : a) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

void on_interrupt_resume(const std::string& journal, const std::string& resume) {
  install("rotbench: interrupted: the journal '" + journal + "' keeps ", true,
          "; resume with: " + resume);
}

void on_interrupt_say(const std::string& why) {
  install("rotbench: interrupted: " + why, false, "");
}

void interrupt_count(std::size_t kept, std::size_t total) {
  const SignalsHeld held;
  g_kept = kept;
  g_total = total;
}

SignalsHeld::SignalsHeld() {
  static_assert(sizeof old_ >= sizeof(sigset_t));
  if (t_depth++ > 0) return;  // held already, by a scope around this one
  const sigset_t set = interrupts();
  ::pthread_sigmask(SIG_BLOCK, &set, reinterpret_cast<sigset_t*>(old_));
  ++g_busy;
  if (g_stopping) {
    --g_busy;
    for (;;) ::pause();  // another thread is handling a signal, and ends the process
  }
}

SignalsHeld::~SignalsHeld() {
  if (--t_depth > 0) return;
  --g_busy;
  ::pthread_sigmask(SIG_SETMASK, reinterpret_cast<sigset_t*>(old_), nullptr);
}

void hold_signals_to_exit() {
  const sigset_t set = interrupts();
  ::pthread_sigmask(SIG_BLOCK, &set, nullptr);
  ++g_busy;
  if (g_stopping) {
    --g_busy;
    for (;;) ::pause();
  }
}

}  // namespace rotbench
