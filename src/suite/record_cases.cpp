// The catalogue's cases: each record kernel's checked run and timed loop, and its
// compute-only build (--rooflines).
#include <algorithm>

#include "suite/cached.hpp"
#include "suite/dump.hpp"
#include "suite/families.hpp"
#include "suite/measure.hpp"

namespace rotbench {
namespace {

// The catalogue's inputs are generated, kept and checked in double on the host: its cases stop
// at 2^22 elements.
constexpr std::size_t kMaxRecordElements = std::size_t{1} << 22;

}  // namespace

std::size_t record_elements(const RecordKernel& kernel, std::size_t n) {
  if (kernel.group == "chain") return std::max<std::size_t>(1024, n / 1024);
  if (kernel.group == "fractal") return std::max<std::size_t>(1024, n / 64);
  return std::min(n, kMaxRecordElements);
}

Suite::RecordCase& Suite::record_setup(const RecordKernel& kernel, std::size_t n) {
  auto& slot = record_cases_[{kernel.name, n}];
  if (slot) return *slot;
  const std::size_t elements = record_elements(kernel, n);
  make_room_for_records(kernel, elements);
  const RecordParams& params = kernel.default_params;
  announce_pipeline(case_name(kGpu, kernel.name, "record", n));
  auto c =
      std::make_unique<RecordCase>(RecordCase{elements,
                                              kernel.inputs(elements, params, options_.seed),
                                              RecordRun(context_, kernel, elements, options_.run),
                                              {},
                                              0,
                                              nullptr});
  c->run.set_inputs(c->records);
  c->run.set_params(params);
  // The first run compiles the shader on lavapipe; it is also the checked one.
  c->run.poison_output();
  c->run.run();
  const std::vector<double> out = c->run.output();
  c->errors = measure_records(kernel, params, c->records, out);
  if (options_.dump) {
    dump_record_case(*options_.dump, case_name(kGpu, kernel.name, "record", n), kernel, params,
                     c->records, out, options_.seed);
  }
  c->work = static_cast<double>(elements) * kernel.flops;
  if (kernel.group == "chain") c->work *= params[0];
  if (kernel.group == "fractal") {
    double iterations = 0;
    for (double v : out) iterations += v;
    c->work = iterations * kernel.flops;
  }
  auto& fresh = record_cases_[{kernel.name, n}];
  fresh = std::move(c);
  return *fresh;
}

// A record kernel (the catalogue): one checked run when its case is set up, then the
// timed loop. A kernel the device cannot run is skipped with the reason, not failed.
void Suite::record_case(benchmark::State& state, const std::string& name,
                        const RecordKernel& kernel, std::size_t n) {
  started(name);
  guard_device_case(state, name, [&] {
    enter_point_count(n);
    if (const auto why = missing_feature(context_.info(), kernel)) {
      const std::string line = name + ": " + *why;
      if (std::find(unsupported_.begin(), unsupported_.end(), line) == unsupported_.end()) {
        unsupported_.push_back(line);
      }
      state.SkipWithError(("skipped: " + *why).c_str());
      return;
    }
    const auto cached = record_cases_.find({kernel.name, n});
    const bool checked_before = cached != record_cases_.end() && cached->second != nullptr;
    RecordCase& c = record_setup(kernel, n);
    const RecordErrors& e = c.errors;
    if (e.unwritten > 0) {
      return fail(state, name, std::to_string(e.unwritten) + " output records were not written");
    }
    const double timed_seconds =
        counting_instructions()
            ? (count_work(state, name, static_cast<double>(c.elements), [&] { c.run.run(); }), 0.0)
            : time_device_runs(state, c.run, checked_before);
    const double bytes = set_record_counters(state, kernel, c.elements, c.work, e);
    const auto count = static_cast<double>(c.elements);
    // Bandwidth against the copy kernel's on packed points at the same count, when it ran.
    const auto copy = ceilings_.find(std::make_tuple(kGpu, Layout::packed, n, 3));
    if (timed_seconds > 0 && copy != ceilings_.end()) {
      const double bps = static_cast<double>(state.iterations()) * count * bytes / timed_seconds;
      state.counters["fraction_of_copy"] = bps / copy->second;
    }
    state.SetLabel(std::string(kernel.group) + "; error in " + std::string(kernel.error_unit));
  });
}

// A record kernel's compute-only build (shaders/lib/records.glsl) on the inputs of its case: the
// rate its arithmetic allows, with one record loaded and one sum stored per invocation. Its one
// checked run verifies that every invocation stored its sum.
void Suite::compute_only_case(benchmark::State& state, const std::string& name,
                              const RecordKernel& kernel, std::size_t n) {
  started(name);
  guard_device_case(state, name, [&] {
    release_all_but(n);
    if (const auto why = missing_feature(context_.info(), kernel)) {
      state.SkipWithError(("skipped: " + *why).c_str());
      return;
    }
    RecordCase& c = record_setup(kernel, n);
    const Variant v = resolve_defaults(options_.run, context_.info(), false).variant;
    const bool checked_before = c.compute_only != nullptr;
    if (!checked_before) {
      announce_pipeline(name);
      c.compute_only =
          std::make_unique<RecordRun>(context_, kernel, c.elements, options_.run, true);
      c.compute_only->set_inputs(c.records);
      c.compute_only->set_params(kernel.default_params);
      c.compute_only->poison_output();
      c.compute_only->run();
      const std::vector<double> out = c.compute_only->output();
      std::size_t unwritten = 0;
      for (std::size_t first = 0; first < c.elements; ++first) {
        // The first element of an invocation: j = 0 of its workgroup's traversal.
        const std::size_t in_group =
            first % (std::size_t{v.workgroup_size} * v.points_per_invocation);
        if (in_group < v.workgroup_size && std::isnan(out[first])) ++unwritten;
      }
      if (unwritten > 0) {
        return fail(state, name, std::to_string(unwritten) + " invocations stored no sum");
      }
    }
    time_device_runs(state, *c.compute_only, checked_before);
    set_compute_only_counters(state, kernel, c.elements, c.work, v.points_per_invocation);
    state.SetLabel(std::string(kernel.group) + "; compute-only build");
  });
}

}  // namespace rotbench
