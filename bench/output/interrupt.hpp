// SIGINT and SIGTERM during `rotbench run`: the run ends with one line on stderr saying how many
// cases its journal keeps and the command that resumes it (or why nothing is kept), and exits
// 130 (SIGINT) or 143 (SIGTERM). The line is made in the handler from text prepared here, with
// only async-signal-safe calls; the signals are held while a journal line or the results file is
// written (in the thread that writes, and the handler, in whichever thread it runs, waits for
// it), so the count is exact and a file is never left half-renamed.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace rotbench {

// `argv` quoted for a POSIX shell, as one line ("rotbench run --json 'a b.json'").
std::string shell_command(const std::vector<std::string>& argv);

// Installs the handlers. With a journal: "rotbench: interrupted: the journal 'J' keeps N of M
// cases; resume with: RESUME". Without one: "rotbench: interrupted: WHY".
void on_interrupt_resume(const std::string& journal, const std::string& resume);
void on_interrupt_say(const std::string& why);
// The journal's cases now, and the run's (0: not known yet).
void interrupt_count(std::size_t kept, std::size_t total);

// SIGINT and SIGTERM held for a scope: blocked in this thread, and waited for in the handler;
// one that arrives is handled at its end.
class SignalsHeld {
 public:
  SignalsHeld();
  ~SignalsHeld();
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  unsigned long long old_[16];  // a sigset_t
};

// Holds them until the process exits: its output is complete, and an interrupt is too late to
// lose anything.
void hold_signals_to_exit();

}  // namespace rotbench
