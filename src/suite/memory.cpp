// The suite's memory policy: a point count the machine cannot hold is refused before anything
// is allocated; cases are kept for the repetitions of an interleaved run up to a budget, and
// released when the run moves on to another point count.
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "common/error.hpp"
#include "suite/cached.hpp"
#include "suite/families.hpp"

namespace rotbench {
namespace {

// Device memory kept for cached cases; past it the cache is emptied before a new case.
constexpr std::size_t kCacheBytes = std::size_t{6} << 30;

// Cases of at most kKeptPoints points cost little to keep: an interleaved suite of small and
// large point counts (the quick suite's submission-bound cases) does not set them up again.
constexpr std::size_t kKeptPoints = std::size_t{1} << 16;

std::size_t device_bytes(const PointKernel& k, Layout layout, StorageFormat format, std::size_t n) {
  return n * bytes_per_point(k, layout, format);
}

std::uint64_t physical_memory() {
  return static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) *
         static_cast<std::uint64_t>(sysconf(_SC_PAGE_SIZE));
}

std::string gib(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / double(1ULL << 30));
  return buf;
}

}  // namespace

void Suite::check_memory() const {
  // Refuse, before allocating anything, a point count this machine cannot hold. Bytes per point
  // at the widest layout (padded vec4): device input and output, the host encoding of the input
  // and the read-back output, the vec3 points, and the CPU families' four float3 arrays when
  // they run. With --no-cpu, 2^28 points need 19 GiB.
  const std::uint64_t ram = physical_memory();
  const std::uint64_t heap = context_.info().heap_bytes;
  const double host_per_point = 2 * 16 + 2 * 16 + 12 + (options_.cpu ? 4 * 12 : 0);
  for (std::size_t n : options_.points) {
    const double need = static_cast<double>(n) * host_per_point;
    const double device_need = static_cast<double>(n) * 2 * 16;
    if (need > 0.9 * static_cast<double>(ram) || device_need > static_cast<double>(heap)) {
      throw Error(ExitCode::usage, "--points " + std::to_string(n) + " needs about " + gib(need) +
                                       " of memory; this machine has " +
                                       gib(static_cast<double>(ram)) + " and device '" +
                                       context_.info().name + "' a heap of " +
                                       gib(static_cast<double>(heap)));
    }
  }
}

void Suite::release_all_but(std::size_t n) {
  if (n <= kKeptPoints) return;
  const auto released = [n](std::size_t m) { return m != n && m > kKeptPoints; };
  std::erase_if(runs_, [&](const auto& r) { return released(std::get<3>(r.first)); });
  std::erase_if(record_cases_, [&](const auto& c) { return released(c.first.second); });
  std::erase_if(inputs_, [&](const auto& i) { return released(i.first.second); });
}

void Suite::make_room_for_run(const PointKernel& kernel, Layout layout, std::size_t n) {
  std::size_t cached = 0;
  for (const auto& [key, run] : runs_) {
    if (run)
      cached += device_bytes(run->kernel(), run->layout(), options_.run.storage, run->count());
  }
  if (cached + device_bytes(kernel, layout, options_.run.storage, n) > kCacheBytes) {
    std::erase_if(runs_, [](const auto& r) { return r.second != nullptr; });
  }
}

void Suite::make_room_for_records(const RecordKernel& kernel, std::size_t elements) {
  // Host records in double (inputs, truth, output) and the device streams.
  const auto bytes_of = [](const RecordKernel& k, std::size_t e) {
    return e * (k.bytes_per_element() +
                8 * static_cast<std::size_t>(k.in0 + k.in1 + k.out + k.truth_size));
  };
  std::size_t cached = 0;
  for (const auto& [key, c] : record_cases_) {
    if (c) cached += bytes_of(c->run.kernel(), c->elements);
  }
  if (cached + bytes_of(kernel, elements) > kCacheBytes) {
    std::erase_if(record_cases_, [](const auto& c) { return c.second != nullptr; });
  }
}

}  // namespace rotbench
