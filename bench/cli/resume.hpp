// --json FILE and --resume: the journal a run keeps beside FILE, or goes on with, and what an
// interrupt says about it (output/journal.hpp, output/interrupt.hpp).
#pragma once

#include <optional>

#include "cli/options.hpp"
#include "output/run_reporter.hpp"
#include "report/output.hpp"

namespace rotbench {

// The journal to go on with, or none; one line and exit 2 for a --resume without one, or a
// journal that a run without --resume would overwrite. A FILE that is a file has its journal
// beside it, locked (`lock`) for the run: a second run on the same FILE is refused, naming the
// first. A stream (a device, FIFO, socket, standard output) has none.
std::optional<JsonOutput> json_output(const RunRequest& request, OutputLock& lock);

// SIGINT and SIGTERM from here on: one line saying what is kept and how to go on.
void handle_interrupts(const std::optional<JsonOutput>& json, const std::vector<std::string>& argv);

// A resumed run on the device it opened: refused when the journal's device differs.
void check_resumed_device(const JsonOutput& json, const vk::DeviceInfo& device);

}  // namespace rotbench
