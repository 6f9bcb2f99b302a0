// Every record kernel (the catalogue) on every CPU Vulkan device, with the validation
// layer on: the output poisoned first and every value checked written, the error against the
// float64 oracle within the kernel's declared bound (but where a known driver defect applies,
// which must still show), the float CPU reference within the same bound, and the Euler kernels
// in all 24 conventions.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <string_view>

#include "accuracy/record_errors.hpp"
#include "catalogue/catalogue.hpp"
#include "common/error.hpp"
#include "gpu_test_devices.hpp"
#include "runner/record_run.hpp"

namespace rotbench {
namespace {

// Elements per case: the chains run K = 1000 steps per element, the fractals up to 256
// iterations per pixel.
std::vector<std::size_t> sizes_for(const RecordKernel& k) {
  if (k.group == "chain") return {1, 63, 4099};
  if (k.group == "fractal") return {1, 20000};
  return {1, 63, 4099, test::kLargeCase / 10};
}

// The Euler kernels in all 24 conventions (at the smaller sizes; the largest runs the default).
std::vector<RecordParams> params_for(const RecordKernel& k, std::size_t n) {
  if (k.euler_order && n < 10000) {
    std::vector<RecordParams> all;
    all.reserve(math::kEulerOrders.size());
    for (const math::EulerOrder& o : math::kEulerOrders) all.push_back(catalogue::euler_params(o));
    return all;
  }
  return {k.default_params};
}

}  // namespace

// gtest prints the parameter by name, not as an address.
void PrintTo(const RecordKernel* k, std::ostream* os) { *os << k->name; }

namespace {

class RecordKernelOnDevice : public ::testing::TestWithParam<const RecordKernel*> {};

// Driver defects that the *_builtin kernels measure: on the elements a defect applies to, the
// device errs above the kernel's bound, and the other elements are held to it. Each is checked
// to be there still, so that a driver that mends one fails here and its entry goes.
struct KnownDeviation {
  std::string_view driver_name;  // VkPhysicalDeviceDriverProperties::driverName
  std::string_view kernel;
  std::string_view what;
  bool (*applies)(const double* in0);
};
constexpr std::array kKnownDeviations{
    KnownDeviation{"SwiftShader driver", "so2_log_builtin",
                   "atan(-0, x < 0) is 0, not -pi: GLSL.std.450 Atan2's quadrant rule broken",
                   [](const double* in0) { return in0[1] == 0 && in0[0] < 0; }}};

const KnownDeviation* deviation_of(const vk::Context& context, const RecordKernel& k) {
  for (const KnownDeviation& d : kKnownDeviations) {
    if (d.driver_name == context.info().driver_name && d.kernel == k.name) return &d;
  }
  return nullptr;
}

// The device's largest error over the elements a deviation leaves alone, after checking that
// every element it applies to does err above the bound.
double max_outside(const KnownDeviation& d, const RecordKernel& k, const RecordParams& p,
                   const Records& records, const std::vector<double>& out) {
  double worst = 0;
  for (std::size_t i = 0; i < records.count; ++i) {
    const double e = element_error(k, p, records, out, i);
    if (d.applies(records.in0.data() + i * static_cast<std::size_t>(k.in0))) {
      EXPECT_GT(e, k.error_bound) << "mended: " << d.what << " (element " << i << ")";
    } else {
      worst = std::max(worst, e);
    }
  }
  return worst;
}

// Runs the kernel at each size, with each parameter set, and checks the device's output and the
// float CPU reference's against the oracle within the kernel's bound.
void check_record_kernel(vk::Context& context, const RecordKernel& k,
                         const std::vector<std::size_t>& sizes, bool every_convention) {
  for (std::size_t n : sizes) {
    SCOPED_TRACE("elements " + std::to_string(n));
    RecordRun run(context, k, n);
    for (const RecordParams& p :
         every_convention ? params_for(k, n) : std::vector<RecordParams>{k.default_params}) {
      SCOPED_TRACE("params " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " +
                   std::to_string(p[2]));
      const Records records = k.inputs(n, p, 7);
      run.set_inputs(records);
      run.set_params(p);
      run.poison_output();
      run.run();
      const std::vector<double> out = run.output();
      const RecordErrors gpu = measure_records(k, p, records, out);
      EXPECT_EQ(gpu.unwritten, 0U);
      // A mean over a handful of pixels says nothing: the fractal bound is checked on images.
      const bool bounded = !k.bound_on_mean || n >= 1000;
      if (const KnownDeviation* d = deviation_of(context, k)) {
        EXPECT_LE(max_outside(*d, k, p, records, out), k.error_bound) << d->what;
      } else if (bounded) {
        EXPECT_LE(gpu.bounded(k), k.error_bound) << "max " << gpu.max << " mean " << gpu.mean;
      }
      const RecordErrors cpu = measure_records(k, p, records, reference_output(k, p, records));
      EXPECT_EQ(cpu.unwritten, 0U);
      if (bounded) {
        EXPECT_LE(cpu.bounded(k), k.error_bound) << "cpu max " << cpu.max << " mean " << cpu.mean;
      }
    }
  }
  EXPECT_EQ(context.validation_messages(), 0U);
}

TEST_P(RecordKernelOnDevice, MatchesOracleWithinBound) {
  const RecordKernel& k = *GetParam();
  const auto devices = test::cpu_devices();
  ASSERT_FALSE(devices.empty()) << "no CPU Vulkan device: run scripts/setup.sh";
  for (std::uint32_t device : devices) {
    vk::Context& context = test::context_for(device);
    SCOPED_TRACE(context.info().driver_info);
    ASSERT_TRUE(context.validation());
    if (const auto why = missing_feature(context.info(), k)) GTEST_SKIP() << *why;
    check_record_kernel(context, k, sizes_for(k), true);
  }
}

// The smoke set of a driver that does not run the whole suite (tests/CMakeLists.txt runs this
// binary once per such driver, with only its ICD): every catalogue kernel at 1000 elements (a
// chain 64) with its default parameters against its oracle within its bound, validation on. A
// kernel the device cannot run is named and left out.
TEST(Smoke, EveryCatalogueKernel) {
  const auto devices = test::cpu_devices();
  ASSERT_FALSE(devices.empty()) << "no CPU Vulkan device";
  for (std::uint32_t device : devices) {
    vk::Context& context = test::context_for(device);
    SCOPED_TRACE(context.info().name + " " + context.info().driver_info);
    for (const RecordKernel& k : record_kernels()) {
      SCOPED_TRACE(std::string(k.name));
      if (const auto why = missing_feature(context.info(), k)) {
        std::printf("left out: %s\n", why->c_str());
        continue;
      }
      check_record_kernel(context, k, {k.group == "chain" ? 64U : 1000U}, false);
    }
  }
}

std::string kernel_name(const ::testing::TestParamInfo<const RecordKernel*>& info) {
  return std::string(info.param->name);
}

std::vector<const RecordKernel*> all_record_kernels() {
  std::vector<const RecordKernel*> out;
  for (const RecordKernel& k : record_kernels()) out.push_back(&k);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, RecordKernelOnDevice, ::testing::ValuesIn(all_record_kernels()),
                         kernel_name);

}  // namespace
}  // namespace rotbench

namespace rotbench {
namespace {

// The output of one poisoned run of k over records, with its default parameters.
std::vector<double> output_of(vk::Context& context, const RecordKernel& k, const Records& records,
                              const RunOptions& options = {}) {
  RecordRun run(context, k, records.count, options);
  run.set_inputs(records);
  run.set_params(k.default_params);
  run.poison_output();
  run.run();
  return run.output();
}

TEST(RecordRun, StagedMemoryAndChunkedDispatchesGiveTheSameBits) {
  const RecordKernel& k = *find_record_kernel("pp_mat3");
  const Records records = k.inputs(100003, k.default_params, 11);
  std::vector<std::vector<double>> results;
  RunOptions chunked;
  chunked.max_points_per_dispatch = 5000;
  chunked.max_segment_bytes = std::size_t{64} * 1024;
  RunOptions staged;
  staged.memory = vk::MemoryMode::staged;
  for (const RunOptions& options : {RunOptions{}, staged, chunked}) {
    results.push_back(output_of(test::default_context(), k, records, options));
  }
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
  EXPECT_EQ(measure_records(k, k.default_params, records, results[0]).unwritten, 0U);
  EXPECT_EQ(test::default_context().validation_messages(), 0U);
}

// A device without shaderRoundingModeRTEFloat32 and ...Float64 (lavapipe with them hidden) runs
// the kernels with their RoundingModeRTE left out: a valid module, which on lavapipe, whose
// arithmetic rounds to nearest either way, gives the same bits as the declared one.
TEST(RecordRun, RoundingModeLeftOutGivesAValidModuleAndTheSameBits) {
  ::setenv("ROTBENCH_HIDE_FEATURES", "shaderRoundingModeRTEFloat32 shaderRoundingModeRTEFloat64",
           1);
  vk::Context without(vk::ContextOptions{"", true});
  ::unsetenv("ROTBENCH_HIDE_FEATURES");
  ASSERT_FALSE(without.info().rounding_rte_f32);
  ASSERT_TRUE(test::default_context().info().rounding_rte_f32);
  for (const std::string_view name : {"so3_exp", "quat_chain_f64"}) {
    SCOPED_TRACE(std::string(name));
    const RecordKernel& k = *find_record_kernel(name);
    const Records records = k.inputs(4099, k.default_params, 5);
    const std::vector<double> stripped = output_of(without, k, records);
    EXPECT_EQ(stripped, output_of(test::default_context(), k, records));
    EXPECT_EQ(measure_records(k, k.default_params, records, stripped).unwritten, 0U);
  }
  EXPECT_EQ(without.validation_messages(), 0U);
  EXPECT_EQ(test::default_context().validation_messages(), 0U);
}

// A device without shaderFloat64 (lavapipe with the feature hidden) refuses the f64 kernels
// with a message naming the feature, before building anything.
TEST(RecordRun, MissingFeatureIsAnUnsupportedErrorNamingIt) {
  ::setenv("ROTBENCH_HIDE_FEATURES", "shaderFloat64", 1);
  vk::Context context(vk::ContextOptions{"", true});
  ::unsetenv("ROTBENCH_HIDE_FEATURES");
  EXPECT_FALSE(context.info().shader_float64);
  const RecordKernel& k = *find_record_kernel("quat_chain_f64");
  ASSERT_TRUE(missing_feature(context.info(), k).has_value());
  try {
    RecordRun run(context, k, 64);
    ADD_FAILURE() << "an f64 kernel ran without shaderFloat64";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::unsupported);
    EXPECT_NE(std::string(e.what()).find("lacks shaderFloat64"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(missing_feature(context.info(), *find_record_kernel("quat_chain")).has_value());
  EXPECT_EQ(context.validation_messages(), 0U);
}

}  // namespace
}  // namespace rotbench
