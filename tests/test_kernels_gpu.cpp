// Every kernel, in every layout, on every CPU Vulkan device present (both lavapipes when
// scripts/setup.sh installed them), against the float64 oracle within its declared bound, with
// the output poisoned first and every float checked written, and the Khronos validation layer
// on (synchronization validation included): any validation message fails the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "accuracy/error_stats.hpp"
#include "accuracy/inputs.hpp"
#include "common/error.hpp"
#include "runner/kernel_run.hpp"
#include "vk/context.hpp"

#include "gpu_test_devices.hpp"

namespace rotbench {
namespace {

using test::context_for;
using test::default_context;

struct Case {
  const PointKernel* kernel;
  Layout layout;
  Addressing addressing;
  StorageFormat storage = StorageFormat::float32;
};

// gtest prints the case by name, not as bytes.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.kernel->name << "/" << to_string(c.layout) << "/" << to_string(c.addressing) << "/"
      << to_string(c.storage);
}

// Every build (kPointBuilds) of every kernel in every layout.
std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const PointBuild& b : kPointBuilds) {
    for (const PointKernel& k : kernels()) {
      for (Layout l : layouts_for(k.dim)) cases.push_back({&k, l, b.addressing, b.storage});
    }
  }
  return cases;
}

RunOptions with(Addressing addressing, StorageFormat storage = StorageFormat::float32) {
  RunOptions options;
  options.addressing = addressing;
  options.storage = storage;
  return options;
}

// Runs the kernel on `points` for every transform case and checks each output.
void check_kernel(vk::Context& context, const PointKernel& kernel, Layout layout,
                  const std::vector<glm::vec3>& points, const RunOptions& options,
                  const std::vector<TransformCase>& rotations) {
  KernelRun run(context, kernel, layout, points.size(), options);
  run.set_points(points);
  for (const TransformCase& c : rotations) {
    run.set_params(kernel.encode(c.transform));
    run.poison_output();
    const Timing t = run.run();
    EXPECT_GT(t.host_seconds, 0.0);
    if (context.info().timestamps) {
      ASSERT_TRUE(t.device_seconds.has_value());
      EXPECT_GT(*t.device_seconds, 0.0);
    }
    const ErrorStats e = measure_output(layout, kernel.dim, points,
                                        kernel.oracle_transform(c.transform), run.output());
    EXPECT_EQ(e.unwritten, 0U) << c.name;
    EXPECT_EQ(e.points, points.size());
    EXPECT_LE(e.max_err_eps, kernel.error_bound_for(options.storage)) << c.name;
    if (kernel.is_copy()) {
      EXPECT_EQ(e.max_abs_err, 0.0) << c.name;
    }
  }
  EXPECT_EQ(context.validation_messages(), 0U);
}

std::vector<glm::vec3> points_with_specials(std::size_t n, int dim,
                                            StorageFormat storage = StorageFormat::float32) {
  auto points = random_points(n, dim, n);
  const auto special = special_points(dim);
  std::copy_n(special.begin(), std::min(n, special.size()), points.begin());
  return storage == StorageFormat::float16 ? to_float16_points(points) : points;
}

class KernelOnDevice : public ::testing::TestWithParam<Case> {};

// On every CPU device (both lavapipes when installed): the devices are found at run time, so
// the test list does not depend on the machine that built it.
TEST_P(KernelOnDevice, MatchesOracleWithinBound) {
  const Case& c = GetParam();
  const auto devices = test::cpu_devices();
  ASSERT_FALSE(devices.empty()) << "no CPU Vulkan device: run scripts/setup.sh";
  for (std::uint32_t device : devices) {
    vk::Context& context = context_for(device);
    SCOPED_TRACE(context.info().driver_info);
    ASSERT_TRUE(context.validation());
    const auto rotations = transform_cases(c.kernel->dim, 17, c.kernel->translates());
    // Not multiples of the workgroup (256 x 4 points), and one a prime past a million (past
    // 100 000 under the sanitizers: test::kLargeCase).
    for (std::size_t n : {1UL, 63UL, 64UL, test::kLargeCase}) {
      SCOPED_TRACE("points " + std::to_string(n));
      check_kernel(context, *c.kernel, c.layout, points_with_specials(n, c.kernel->dim, c.storage),
                   with(c.addressing, c.storage), rotations);
    }
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string name = std::string(info.param.kernel->name) + "_";
  name += to_string(info.param.layout);
  if (info.param.addressing != Addressing::device_address) {
    std::string addressing(to_string(info.param.addressing));
    std::replace(addressing.begin(), addressing.end(), '-', '_');
    name += "_";
    name += addressing;
  }
  if (info.param.storage != StorageFormat::float32) {
    name += "_";
    name += to_string(info.param.storage);
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(AllKernels, KernelOnDevice, ::testing::ValuesIn(all_cases()), case_name);

// The smoke set of a driver that does not run the whole suite (tests/CMakeLists.txt runs this
// binary once per such driver, with only its ICD): every point kernel in every layout, in the
// default build, at 1000 points against the oracle within its bound, validation on.
TEST(Smoke, EveryPointKernelInEveryLayout) {
  const auto devices = test::cpu_devices();
  ASSERT_FALSE(devices.empty()) << "no CPU Vulkan device";
  for (std::uint32_t device : devices) {
    vk::Context& context = context_for(device);
    SCOPED_TRACE(context.info().name + " " + context.info().driver_info);
    for (const PointKernel& k : kernels()) {
      for (Layout layout : layouts_for(k.dim)) {
        SCOPED_TRACE(std::string(k.name) + " " + std::string(to_string(layout)));
        check_kernel(context, k, layout, points_with_specials(1000, k.dim), {},
                     transform_cases(k.dim, 17, k.translates()));
      }
    }
  }
}

// The plain shaders (shaders/kernels/plain/) in every layout, on every driver (a smoke case): at
// the plain family's 256 x 4 and at rotbench's other shapes (so that their indexing holds for
// any variant), against the oracle within the kernel's bound, every output written, validation
// on.
TEST(Smoke, PlainShadersMatchTheOracleInEveryLayoutAndShape) {
  const auto devices = test::cpu_devices();
  ASSERT_FALSE(devices.empty()) << "no CPU Vulkan device";
  int plain = 0;
  for (std::uint32_t device : devices) {
    vk::Context& context = context_for(device);
    SCOPED_TRACE(context.info().name + " " + context.info().driver_info);
    for (const PointKernel& k : kernels()) {
      if (k.plain_shader.empty()) continue;
      ++plain;
      for (Layout layout : layouts_for(k.dim)) {
        const std::uint32_t widest = std::min(512U, context.info().max_workgroup_size_x);
        for (const Variant v : {Variant{256, 4}, Variant{widest, 16}, Variant{64, 1}}) {
          SCOPED_TRACE(std::string(k.name) + " " + std::string(to_string(layout)) + " " +
                       std::to_string(v.workgroup_size) + "x" +
                       std::to_string(v.points_per_invocation));
          RunOptions options = with(Addressing::descriptors);
          options.plain = true;
          options.variant = v;
          for (std::size_t n : {1UL, 1000UL, 10007UL}) {
            check_kernel(context, k, layout, points_with_specials(n, k.dim), options,
                         transform_cases(k.dim, 17, k.translates()));
          }
        }
      }
    }
  }
  EXPECT_GE(plain, 2);  // copy and quat_fast at least
}

// A plain run needs what its shader reads: descriptors over float32, and a kernel with one.
TEST(KernelRun, PlainRunsRefuseWhatTheirShadersCannotRead) {
  vk::Context& context = default_context();
  RunOptions options = with(Addressing::device_address);
  options.plain = true;
  EXPECT_THROW(KernelRun(context, *find_kernel("quat_fast"), Layout::padded, 64, options), Error);
  options.addressing = Addressing::descriptors;
  EXPECT_THROW(KernelRun(context, *find_kernel("mat3"), Layout::padded, 64, options), Error);
  EXPECT_EQ(context.validation_messages(), 0U);
}

TEST(KernelRun, DefaultDeviceIsTheNewestCpuDevice) {
  const auto devices = vk::list_devices();
  ASSERT_FALSE(devices.empty())
      << "no Vulkan device: install mesa-vulkan-drivers (scripts/setup.sh)";
  std::uint32_t newest = 0;
  for (const auto& d : devices) {
    if (d.type == "cpu") newest = std::max(newest, d.api_version_raw);
  }
  EXPECT_EQ(default_context().info().api_version_raw, newest);
  EXPECT_EQ(default_context().info().type, "cpu");
}

// Small allocations and dispatches force the paths that 256M points take on lavapipe: a point
// array split over many allocations, and many dispatches per run (in the descriptor build, each
// bound at its own offset).
TEST(KernelRun, ChunkedDispatchesAndSegmentsGiveTheSameResult) {
  RunOptions options;
  // Odd, so the descriptor build must round dispatches to minStorageBufferOffsetAlignment.
  options.max_points_per_dispatch = 5001;
  options.max_segment_bytes = std::size_t{64} * 1024;
  const auto rotations = transform_cases(3, 2);
  for (const auto& [addressing, storage] : kPointBuilds) {
    options.addressing = addressing;
    options.storage = storage;
    for (Layout layout : layouts_for(3)) {
      SCOPED_TRACE(std::string(to_string(layout)) + " " + std::string(to_string(addressing)) + " " +
                   std::string(to_string(storage)));
      const auto points = points_with_specials(100003, 3, storage);
      KernelRun probe(default_context(), *find_kernel("quat_fast"), layout, points.size(), options);
      probe.set_points(points);
      probe.set_params(find_kernel("quat_fast")->encode(rotations[1].transform));
      probe.run();
      EXPECT_GT(probe.dispatches(), 20U);
      check_kernel(default_context(), *find_kernel("quat_fast"), layout, points, options,
                   rotations);
      check_kernel(default_context(), *find_kernel("complex"),
                   layout == Layout::packed ? Layout::padded : layout,
                   points_with_specials(100003, 2, storage), options, transform_cases(2, 2));
    }
  }
}

TEST(KernelRun, StagedMemoryGivesTheSameBitsAsMapped) {
  const PointKernel& k = *find_kernel("quat_sandwich");
  const Transform q = transform_cases(3, 8)[7].transform;
  for (StorageFormat storage : kStorageFormats) {
    SCOPED_TRACE(std::string(to_string(storage)));
    const auto points = points_with_specials(300007, 3, storage);
    std::vector<float> results[2];
    int i = 0;
    for (vk::MemoryMode mode : {vk::MemoryMode::mapped, vk::MemoryMode::staged}) {
      RunOptions options = with(Addressing::device_address, storage);
      options.memory = mode;
      KernelRun run(default_context(), k, Layout::soa, points.size(), options);
      run.set_points(points);
      run.set_params(k.encode(q));
      run.poison_output();
      run.run();
      results[i++] = run.output();
    }
    EXPECT_EQ(std::memcmp(results[0].data(), results[1].data(), results[0].size() * sizeof(float)),
              0);
  }
  EXPECT_EQ(default_context().validation_messages(), 0U);
}

// A device whose timestamps tick every P ns (ROTBENCH_TIMESTAMP_PERIOD_NS emulates one over
// lavapipe's 1 ns counter; AMD's tick is 10 or 40 ns, Intel's 83.333): a run's device time is a
// whole number of P-ns ticks, so the period was applied to a tick count, and lies inside the
// host clock's interval from submit to fence, so it was applied once, for a whole and a
// fractional period.
TEST(KernelRun, DeviceTimeIsInTicksOfTheDevicesTimestampPeriod) {
  if (!default_context().info().timestamps) GTEST_SKIP() << "the device has no timestamps";
  const PointKernel& k = *find_kernel("quat_fast");
  const auto points = points_with_specials(1 << 20, 3);
  for (const char* period : {"40", "83.333"}) {
    SCOPED_TRACE(std::string("period ") + period + " ns");
    setenv("ROTBENCH_TIMESTAMP_PERIOD_NS", period, 1);
    vk::Context context({"", true});
    unsetenv("ROTBENCH_TIMESTAMP_PERIOD_NS");
    const double tick_ns = context.info().timestamp_period_ns;
    EXPECT_DOUBLE_EQ(tick_ns, static_cast<double>(std::strtof(period, nullptr)));
    KernelRun run(context, k, Layout::soa, points.size());
    run.set_points(points);
    run.set_params(k.encode(transform_cases(3, 2)[1].transform));
    for (int r = 0; r < 5; ++r) {
      const Timing t = run.run();
      ASSERT_TRUE(t.device_seconds.has_value());
      const double ticks = *t.device_seconds * 1e9 / tick_ns;
      EXPECT_GE(ticks, 1.0);
      EXPECT_NEAR(ticks, std::round(ticks), 1e-4) << *t.device_seconds;
      EXPECT_LE(*t.device_seconds, t.host_seconds);
    }
    EXPECT_EQ(context.validation_messages(), 0U);
  }
}

// The poison check itself: an output poisoned and never written is counted unwritten, every
// coordinate of it, in both storage formats (float16 holds the poison NaN narrowed, still a NaN).
TEST(KernelRun, PoisonedOutputThatNoKernelWroteIsCountedUnwritten) {
  for (StorageFormat storage : kStorageFormats) {
    SCOPED_TRACE(std::string(to_string(storage)));
    const auto points = points_with_specials(1000, 3, storage);
    KernelRun run(default_context(), *find_kernel("mat3"), Layout::padded, points.size(),
                  with(Addressing::device_address, storage));
    run.set_points(points);
    run.poison_output();
    const ErrorStats e = measure_output(Layout::padded, 3, points, Transform{}, run.output());
    EXPECT_EQ(e.unwritten, points.size() * 4);
  }
}

// A float16 array takes only float16 values: anything else would reach the device rounded while
// the oracle saw the float, and be counted as the kernel's error.
TEST(KernelRun, Float16StorageRefusesPointsThatAreNotFloat16Values) {
  const std::vector<glm::vec3> points{{0.5F, 0.25F, 1.0F}, {0.1F, 0.0F, 0.0F}};
  KernelRun run(default_context(), *find_kernel("mat3"), Layout::packed, points.size(),
                with(Addressing::device_address, StorageFormat::float16));
  try {
    run.set_points(points);
    ADD_FAILURE() << "0.1 is not a float16 value";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a float16 value"), std::string::npos) << e.what();
  }
  run.set_points(to_float16_points(points));
}

// Small-N batching: the run recorded three times in one submission, the repeats ordered by
// barriers, still writes every point (poisoned before) within its bound, validation silent.
TEST(KernelRun, RunsPerSubmitRepeatsTheDispatches) {
  RunOptions options;
  options.runs_per_submit = 3;
  options.max_points_per_dispatch = 5001;
  const auto points = points_with_specials(20011, 3);
  KernelRun probe(default_context(), *find_kernel("mat3"), Layout::soa, points.size(), options);
  probe.set_points(points);
  probe.run();
  EXPECT_EQ(probe.dispatches(), 3U * 5U);  // 20011 points in dispatches of at most 5001
  check_kernel(default_context(), *find_kernel("mat3"), Layout::soa, points, options,
               transform_cases(3, 3));
}

TEST(KernelRun, InjectedFaultsLeaveResultsUnchanged) {
  RunOptions options;
  options.faults = {.extra_work = 1.0, .extra_submits = 2};
  check_kernel(default_context(), *find_kernel("mat3"), Layout::padded,
               points_with_specials(70001, 3), options, transform_cases(3, 3));
}

// Past maxStorageBufferRange (128 MiB): 20M padded points are 320 MiB per array, 64M are 1 GiB.
// The descriptor build splits them into dispatches that each bind at most that range.
TEST(KernelRun, TwentyMillionPointsEveryKernel) {
  for (const PointKernel& k : kernels()) {
    SCOPED_TRACE(std::string(k.name));
    check_kernel(default_context(), k, Layout::padded, points_with_specials(20000000, k.dim), {},
                 {transform_cases(k.dim, 5, k.translates()).back()});
  }
  for (const char* name : {"copy", "quat_fast"}) {
    SCOPED_TRACE(std::string(name) + " descriptors");
    const PointKernel& k = *find_kernel(name);
    const auto points = points_with_specials(20000000, 3);
    KernelRun probe(default_context(), k, Layout::padded, points.size(),
                    with(Addressing::descriptors));
    probe.set_points(points);
    probe.run();
    EXPECT_GE(probe.dispatches(), 3U);  // 320 MiB in ranges of at most 128 MiB
    check_kernel(default_context(), k, Layout::padded, points, with(Addressing::descriptors),
                 {transform_cases(3, 5).back()});
  }
}

TEST(KernelRun, SixtyFourMillionPointsValidationSilent) {
  check_kernel(default_context(), *find_kernel("quat_fast"), Layout::padded,
               points_with_specials(64U << 20, 3), {}, {transform_cases(3, 6).back()});
}

TEST(KernelRun, FenceTimeoutIsAnErrorNotAHang) {
  RunOptions options;
  options.fence_timeout = std::chrono::milliseconds(0);
  const auto points = random_points(4U << 20, 3, 1);
  KernelRun run(default_context(), *find_kernel("quat_sandwich"), Layout::padded, points.size(),
                options);
  run.set_points(points);
  try {
    run.run();
    // A device that finishes 4M points before the first poll is legal; the wait path then ran.
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::timeout);
    EXPECT_NE(std::string(e.what()).find("timed out"), std::string::npos);
  }
  default_context().device().waitIdle();
}

}  // namespace
}  // namespace rotbench

namespace rotbench {
namespace {

// GLSL `precise` forbids the driver's compiler to reassociate or fuse the formula's operations,
// so the precise kernel computes it as the CPU reference does (built with -ffp-contract=off): it
// is never further from it, value for value, than the default build, which the driver may
// rewrite (lavapipe reassociates the last sum). The counts are printed for the report.
TEST(KernelRun, PreciseVariantIsAtLeastAsCloseToTheFormulaAsWritten) {
  const auto points = random_points(100003, 3, 21);
  const Transform q = transform_cases(3, 22).back().transform;
  const PointKernel& fast = *find_kernel("quat_fast");
  const PointParams params = fast.encode(q);
  std::vector<float> cpu(points.size() * 3);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::vec3 r = fast.reference(params, points[i]);
    for (int c = 0; c < 3; ++c) cpu[i * 3 + static_cast<std::size_t>(c)] = r[c];
  }
  for (std::uint32_t device : test::cpu_devices()) {
    vk::Context& context = context_for(device);
    std::size_t differ[2] = {0, 0};
    int v = 0;
    for (const char* name : {"quat_fast", "quat_fast_precise"}) {
      KernelRun run(context, *find_kernel(name), Layout::packed, points.size());
      run.set_points(points);
      run.set_params(params);
      run.poison_output();
      run.run();
      const std::vector<float> out = run.output();
      for (std::size_t i = 0; i < out.size(); ++i) {
        if (out[i] != cpu[i]) ++differ[v];
      }
      ++v;
    }
    std::printf("%s: values differing from the CPU formula: default %zu, precise %zu of %zu\n",
                context.info().driver_info.c_str(), differ[0], differ[1], cpu.size());
    EXPECT_LE(differ[1], differ[0]) << context.info().driver_info;
    EXPECT_EQ(context.validation_messages(), 0U);
  }
}

}  // namespace
}  // namespace rotbench
