#include "cli/run.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "cli/counting.hpp"
#include "cli/device.hpp"
#include "cli/identity.hpp"
#include "cli/resume.hpp"
#include "common/error.hpp"
#include "output/gb_json.hpp"
#include "output/journal_check.hpp"
#include "output/progress.hpp"
#include "output/results_table.hpp"
#include "output/run_reporter.hpp"
#include "suite/instruction_count.hpp"

namespace rotbench {
namespace {

// --dump: a folder that exists or can be made, and can be written in; locked for the run.
OutputLock lock_dump(const std::optional<std::filesystem::path>& dump) {
  if (!dump) return {};
  const std::filesystem::path& path = *dump;
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec)) {
    throw Error(ExitCode::usage, "--dump '" + path.string() + "' is a file, not a folder");
  }
  std::filesystem::create_directories(path, ec);
  const std::filesystem::path probe_path = path / ".rotbench-probe";
  std::ofstream probe(probe_path);
  if (ec || !probe) throw Error(ExitCode::usage, "cannot write in --dump '" + path.string() + "'");
  probe.close();
  std::filesystem::remove(probe_path);
  return {path, "--dump '" + path.string() + "'", counting_instructions()};
}

// Google Benchmark started with the plan's arguments; one it does not know is refused. It keeps
// argv[0] (the context's "executable"), so `args` and `argv` must outlive the run.
void start_benchmark(std::vector<std::string>& args, std::vector<char*>& argv) {
  argv.clear();
  for (std::string& a : args) argv.push_back(a.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  if (argc > 1) {
    throw Error(ExitCode::usage, std::string("unrecognized benchmark flag '") + argv[1] + "'");
  }
}

// The suite's cases run and reported; the exit status from what they did.
int run_cases(Suite& suite, std::vector<std::string>& benchmark_args,
              std::optional<JsonOutput> output) {
  std::vector<char*> benchmark_argv;
  start_benchmark(benchmark_args, benchmark_argv);
  if (output && output->resumed) {
    // Before any case runs: what the journal carries into the file must be this run's.
    check_journal(journal_path(output->path), *output->resumed,
                  run_shape(suite.case_names(), benchmark_args,
                            context_text(benchmark::BenchmarkReporter::Context())));
  }
  // Said here, not where the journal was read: choosing the device may start this program again,
  // and a journal refused says only why.
  if (output && !output->note.empty()) std::fprintf(stderr, "rotbench: %s\n", output->note.c_str());
  ResultsTable table(counting_instructions());
  const std::size_t total = suite.case_names().size();
  Progress progress(total, total - suite.cases());
  suite.on_case_start([&progress](const std::string& name) { progress.started(name); });
  if (output) {
    output->identity = on_device(output->identity, suite.device());
    output->identity.cases = total;
    output->case_order = suite.case_names();
  }
  RunReporter reporter(table, progress, std::move(output));
  if (suite.cases() == 0) {
    // A resumed run whose journal holds every case: only the file is left to write.
    std::fprintf(stderr, "rotbench: the journal holds every case of the run\n");
    reporter.Finalize();
  } else if (benchmark::RunSpecifiedBenchmarks(&reporter) == 0) {
    return static_cast<int>(ExitCode::usage);  // Google Benchmark said which filter
  }
  benchmark::Shutdown();
  reporter.write_json();
  // Skipped cases were each reported on one line; a run that could run none of them failed.
  if (!table.skipped().empty() && table.skipped().size() == total) {
    return static_cast<int>(ExitCode::unsupported);
  }
  if (!table.failed().empty()) {
    std::fprintf(stderr, "rotbench: %zu case(s) failed\n", table.failed().size());
    return static_cast<int>(ExitCode::failure);
  }
  return 0;
}

}  // namespace

int run_plan(RunPlan plan) {
  const RunRequest& r = plan.request;
  OutputLock json_lock;
  const std::optional<JsonOutput> json = json_output(r, json_lock);
  const OutputLock dump_lock = lock_dump(r.dump);
  handle_interrupts(json, r.argv);
  plan.suite.context.device = device_in_this_process(r.device, r.argv);
  // --json - (or /dev/stdout): the JSON alone on stdout, the table and messages on stderr.
  if (json && json->target.fd == STDOUT_FILENO) route_stdout_to_stderr();
  if (r.count_instructions && !counting_instructions()) {
    return count_under_callgrind(plan.suite.context, r.argv);
  }
  Suite suite(plan.suite);
  if (json) check_resumed_device(*json, suite.device());
  const vk::DeviceInfo& d = suite.device();
  std::printf("rotbench: device %s (%s, Vulkan %s)%s\n", d.name.c_str(),
              d.driver_info.empty() ? d.driver_name.c_str() : d.driver_info.c_str(),
              d.api_version.c_str(), r.validation ? ", validation on" : "");
  std::set<std::string> finished;
  if (json && json->resumed) {
    for (const JournalCase& c : json->resumed->cases) finished.insert(c.name);
  }
  suite.register_benchmarks(finished);
  std::string command = r.argv[0];
  for (std::size_t i = 1; i < r.argv.size(); ++i) command += " " + r.argv[i];
  benchmark::AddCustomContext("rotbench_command", command);
  return run_cases(suite, plan.benchmark_args, json);
}

}  // namespace rotbench
