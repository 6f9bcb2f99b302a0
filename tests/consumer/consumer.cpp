// rotbench_consumer DOC_DIR: runs consumer.comp, compiled against an installed rotbench's GLSL
// library, on lavapipe with the Khronos validation layer on, and holds each result against a
// float64 reference to the bound the installed docs state:
//   portable_sin     DOC_DIR/trig.md, "|error| <= 2.5u absolute for |x| < 6433"
//   portable_atan2   DOC_DIR/trig.md, "|error| <= 4.5u + 1 ulp of the result"
//   quat_rotate_fast DOC_DIR/reference.md, the bounds table's `quat_fast` row, "8 eps |v|"
// The numbers are read from those sentences, not written here, so that the test holds the
// library to what its documentation says. Exits 1 on any error beyond a bound, on any
// validation message, and on a document that no longer says one of them.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "consumer.h"

namespace {

constexpr double kU = 0x1p-24;  // half an ulp of 1: docs/trig.md's u
constexpr double kEps = 0x1p-23;
constexpr std::uint32_t kIn = 10;  // floats per input record (consumer.comp)
constexpr std::uint32_t kOut = 5;

struct Bounds {
  double sin_u = 0;
  double sin_domain = 0;
  double atan2_u = 0;  // plus 1 ulp of the result
  double quat_fast_eps = 0;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The first group of `pattern` in the document, or an error naming what is missing.
double stated(const std::string& doc, const std::string& path, const char* pattern, int group = 1) {
  std::smatch m;
  if (!std::regex_search(doc, m, std::regex(pattern))) {
    throw std::runtime_error(path + " no longer states the bound /" + pattern + "/");
  }
  return std::stod(m[group].str());
}

Bounds read_bounds(const std::string& doc_dir) {
  const std::string trig_path = doc_dir + "/trig.md";
  const std::string reference_path = doc_dir + "/reference.md";
  const std::string trig = read_file(trig_path);
  const std::string reference = read_file(reference_path);
  const char* sin_rule = R"(\*\*\|error\| <= ([0-9.]+)u absolute for \|x\| < ([0-9]+)\*\*)";
  Bounds b;
  b.sin_u = stated(trig, trig_path, sin_rule);
  b.sin_domain = stated(trig, trig_path, sin_rule, 2);
  b.atan2_u =
      stated(trig, trig_path, R"(\*\*\|error\| <=\s+([0-9.]+)u \+ 1 ulp of the result\*\*)");
  b.quat_fast_eps =
      stated(reference, reference_path, R"(\| `quat_fast` \| ([0-9.]+) eps \\\|v\\\| \|)");
  return b;
}

struct Inputs {
  std::vector<float> records;  // kIn floats each
  std::vector<double> q;       // the exact unit quaternion each float q was rounded from
};

void add(Inputs& in, float x, float y, float ax, const double (&q)[4], const float (&v)[3]) {
  in.records.insert(in.records.end(),
                    {x, y, ax, static_cast<float>(q[0]), static_cast<float>(q[1]),
                     static_cast<float>(q[2]), static_cast<float>(q[3]), v[0], v[1], v[2]});
  in.q.insert(in.q.end(), q, q + 4);
}

// Seeded random elements over each function's domain, after the worst cases docs/trig.md and
// docs/reference.md name, where a bound is nearest to being reached.
Inputs make_inputs(const Bounds& b, std::uint32_t count) {
  Inputs in;
  const double worst_q[4] = {-0.96045896515852813, 0.060340930604895641, -0.27097010866807286,
                             -0.02127788872885214};
  add(in, 6398.61572f, 0.971041203f, -1.0f, worst_q, {0.123326495f, 0.0455530919f, -0.529981613f});
  add(in, 3751.18677f, -3.80772121e-07f, -2.53908638e-07f, worst_q, {1, 0, 0});
  add(in, 1131.75793f, 1.82476043e-20f, 8.01952583e+17f, worst_q, {0, 1, 0});
  add(in, -0.0f, -0.0f, -1.0f, worst_q, {0, 0, 1});
  add(in, 0.0f, 0.0f, 0.0f, worst_q, {0, 0, 0.5f});
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_real_distribution<double> mantissa(1, 2);
  std::uniform_int_distribution<int> exponent(-60, 60);
  std::normal_distribution<double> normal;
  const auto signed_pow2 = [&] {
    return static_cast<float>(std::ldexp(mantissa(rng), exponent(rng)) * (unit(rng) < 0 ? -1 : 1));
  };
  const double domain = std::nextafter(static_cast<float>(b.sin_domain), 0.0f);
  while (in.q.size() / 4 < count) {
    double q[4];
    double norm = 0;
    for (double& c : q) {
      c = normal(rng);
      norm += c * c;
    }
    for (double& c : q) c /= std::sqrt(norm);
    const auto x = static_cast<float>(unit(rng) * (in.q.size() % 8 == 0 ? domain : 4.0));
    add(in, x, signed_pow2(), signed_pow2(), q,
        {static_cast<float>(unit(rng)), static_cast<float>(unit(rng)),
         static_cast<float>(unit(rng))});
  }
  return in;
}

std::uint32_t memory_type(const vk::raii::PhysicalDevice& device, std::uint32_t bits) {
  const auto props = device.getMemoryProperties();
  const auto wanted =
      vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent;
  for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i) {
    if ((bits & (1u << i)) != 0 && (props.memoryTypes[i].propertyFlags & wanted) == wanted)
      return i;
  }
  throw std::runtime_error("no host-visible coherent memory");
}

// The buffer is declared after its memory, so that it is destroyed first.
struct HostBuffer {
  vk::raii::DeviceMemory memory;
  vk::raii::Buffer buffer;
  void* data;
};

HostBuffer make_buffer(const vk::raii::PhysicalDevice& physical, const vk::raii::Device& device,
                       vk::DeviceSize bytes) {
  vk::raii::Buffer buffer(device,
                          vk::BufferCreateInfo({}, bytes, vk::BufferUsageFlagBits::eStorageBuffer));
  const auto needs = buffer.getMemoryRequirements();
  vk::raii::DeviceMemory memory(
      device, vk::MemoryAllocateInfo(needs.size, memory_type(physical, needs.memoryTypeBits)));
  buffer.bindMemory(*memory, 0);
  void* data = memory.mapMemory(0, bytes);
  return {std::move(memory), std::move(buffer), data};
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                          VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data,
                                          void* count) {
  ++*static_cast<int*>(count);
  std::fprintf(stderr, "rotbench_consumer: validation: %s\n", data->pMessage);
  return VK_FALSE;
}

// The device's results for every record: kOut floats each. Validation messages are counted in
// `messages`.
std::vector<float> run_on_lavapipe(const std::vector<float>& records, int& messages) {
  const auto count = static_cast<std::uint32_t>(records.size() / kIn);
  vk::raii::Context context;
  const std::array<const char*, 1> layers{"VK_LAYER_KHRONOS_validation"};
  const std::array<const char*, 1> extensions{VK_EXT_DEBUG_UTILS_EXTENSION_NAME};
  const vk::ApplicationInfo app("rotbench_consumer", 1, nullptr, 0, VK_API_VERSION_1_2);
  // Synchronization validation too, as rotbench's own tests run: a missing barrier is an error.
  const std::array enables{vk::ValidationFeatureEnableEXT::eSynchronizationValidation};
  const vk::ValidationFeaturesEXT features(enables, {});
  vk::raii::Instance instance(context,
                              vk::InstanceCreateInfo({}, &app, layers, extensions, &features));
  using Severity = vk::DebugUtilsMessageSeverityFlagBitsEXT;
  using Type = vk::DebugUtilsMessageTypeFlagBitsEXT;
  const vk::raii::DebugUtilsMessengerEXT messenger(
      instance,
      vk::DebugUtilsMessengerCreateInfoEXT({}, Severity::eWarning | Severity::eError,
                                           Type::eGeneral | Type::eValidation | Type::ePerformance,
                                           &on_message, &messages));

  // The system's lavapipe: the device whose driver is Mesa's llvmpipe, and which takes the
  // RoundingModeRTE that rounding.glsl declares.
  vk::raii::PhysicalDevices devices(instance);
  const vk::raii::PhysicalDevice* lavapipe = nullptr;
  for (const auto& d : devices) {
    const auto chain =
        d.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceVulkan12Properties>();
    const auto& v12 = chain.get<vk::PhysicalDeviceVulkan12Properties>();
    if (v12.driverID == vk::DriverId::eMesaLlvmpipe && v12.shaderRoundingModeRTEFloat32 != 0) {
      lavapipe = &d;
      break;
    }
  }
  if (lavapipe == nullptr)
    throw std::runtime_error("no lavapipe device (apt-get install mesa-vulkan-drivers)");
  std::printf("rotbench_consumer: device %s\n", lavapipe->getProperties().deviceName.data());

  std::uint32_t family = 0;
  const auto families = lavapipe->getQueueFamilyProperties();
  while (!(families.at(family).queueFlags & vk::QueueFlagBits::eCompute)) ++family;
  const float priority = 1;
  const vk::DeviceQueueCreateInfo queue_info({}, family, 1, &priority);
  vk::raii::Device device(*lavapipe, vk::DeviceCreateInfo({}, queue_info));
  vk::raii::Queue queue(device, family, 0);

  HostBuffer input = make_buffer(*lavapipe, device, records.size() * sizeof(float));
  HostBuffer output = make_buffer(*lavapipe, device, std::size_t{count} * kOut * sizeof(float));
  std::memcpy(input.data, records.data(), records.size() * sizeof(float));

  const std::array bindings{vk::DescriptorSetLayoutBinding(0, vk::DescriptorType::eStorageBuffer, 1,
                                                           vk::ShaderStageFlagBits::eCompute),
                            vk::DescriptorSetLayoutBinding(1, vk::DescriptorType::eStorageBuffer, 1,
                                                           vk::ShaderStageFlagBits::eCompute)};
  vk::raii::DescriptorSetLayout set_layout(device, vk::DescriptorSetLayoutCreateInfo({}, bindings));
  const vk::DescriptorSetLayout set_layout_handle = *set_layout;
  const vk::PushConstantRange push(vk::ShaderStageFlagBits::eCompute, 0, sizeof(std::uint32_t));
  vk::raii::PipelineLayout layout(device,
                                  vk::PipelineLayoutCreateInfo({}, set_layout_handle, push));
  vk::raii::ShaderModule module(
      device, vk::ShaderModuleCreateInfo({}, sizeof(spirv_consumer), spirv_consumer));
  const vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute, *module,
                                                "main");
  vk::raii::Pipeline pipeline(device, nullptr, vk::ComputePipelineCreateInfo({}, stage, *layout));

  const vk::DescriptorPoolSize pool_size(vk::DescriptorType::eStorageBuffer, 2);
  vk::raii::DescriptorPool pool(
      device, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1,
                                           pool_size));
  vk::raii::DescriptorSets sets(device, vk::DescriptorSetAllocateInfo(*pool, set_layout_handle));
  const vk::DescriptorBufferInfo in_info(*input.buffer, 0, VK_WHOLE_SIZE);
  const vk::DescriptorBufferInfo out_info(*output.buffer, 0, VK_WHOLE_SIZE);
  device.updateDescriptorSets(
      {vk::WriteDescriptorSet(*sets[0], 0, 0, vk::DescriptorType::eStorageBuffer, {}, in_info),
       vk::WriteDescriptorSet(*sets[0], 1, 0, vk::DescriptorType::eStorageBuffer, {}, out_info)},
      {});

  vk::raii::CommandPool command_pool(device, vk::CommandPoolCreateInfo({}, family));
  vk::raii::CommandBuffers commands(
      device, vk::CommandBufferAllocateInfo(*command_pool, vk::CommandBufferLevel::ePrimary, 1));
  const vk::raii::CommandBuffer& cb = commands[0];
  cb.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
  cb.bindPipeline(vk::PipelineBindPoint::eCompute, *pipeline);
  cb.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *layout, 0, *sets[0], {});
  cb.pushConstants<std::uint32_t>(*layout, vk::ShaderStageFlagBits::eCompute, 0, count);
  cb.dispatch((count + 63) / 64, 1, 1);
  // The host reads what the shader wrote.
  const vk::MemoryBarrier to_host(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost,
                     {}, to_host, {}, {});
  cb.end();
  vk::raii::Fence fence(device, vk::FenceCreateInfo());
  const vk::CommandBuffer cb_handle = *cb;
  queue.submit(vk::SubmitInfo({}, {}, cb_handle), *fence);
  if (device.waitForFences(*fence, VK_TRUE, 60'000'000'000ULL) != vk::Result::eSuccess) {
    throw std::runtime_error("the dispatch did not finish in 60 s");
  }
  std::vector<float> results(std::size_t{count} * kOut);
  std::memcpy(results.data(), output.data, results.size() * sizeof(float));
  return results;
}

// An ulp of a float result whose exact value is v (0 for v = 0, which must then come out exact).
double ulp_of(double v) {
  if (v == 0) return 0;
  return std::ldexp(1.0, std::ilogb(v) - 23);
}

struct Worst {
  const char* what;
  const char* unit;
  double bound;
  double error = 0;  // in the bound's unit
  std::size_t at = 0;
  void hold(double e, std::size_t i) {
    if (std::isnan(error)) return;  // a NaN is the worst of all, and stays
    if (std::isnan(e) || e > error) {
      error = e;
      at = i;
    }
  }
  bool report() const {
    const bool ok = error <= bound;
    std::printf("rotbench_consumer: %-16s max %.4g %s, bound %.4g, at element %zu: %s\n", what,
                error, unit, bound, at, ok ? "ok" : "BEYOND THE BOUND");
    return ok;
  }
};

int run(const std::string& doc_dir) {
  const Bounds b = read_bounds(doc_dir);
  const Inputs in = make_inputs(b, 1u << 16);
  int messages = 0;
  const std::vector<float> out = run_on_lavapipe(in.records, messages);

  Worst sin{"portable_sin", "u", b.sin_u};
  Worst atan2{"portable_atan2", "of (bound u + 1 ulp of the result)", 1};
  Worst rotate{"quat_rotate_fast", "eps |v|", b.quat_fast_eps};
  for (std::size_t i = 0; i < in.q.size() / 4; ++i) {
    const float* r = &in.records[i * kIn];
    const float* o = &out[i * kOut];
    sin.hold(std::abs(o[0] - std::sin(double{r[0]})) / kU, i);
    const double exact = std::atan2(double{r[1]}, double{r[2]});
    const double allowed = b.atan2_u * kU + ulp_of(exact);
    atan2.hold(std::abs(o[1] - exact) / allowed, i);
    // The float64 oracle: R(q) v with R the rotation matrix of the exact unit q, a formula
    // independent of the shader's cross products.
    const double* q = &in.q[i * 4];
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    double err2 = 0, norm2 = 0;
    for (int row = 0; row < 3; ++row) {
      double e = 0;
      for (int col = 0; col < 3; ++col) e += R[row][col] * r[7 + col];
      err2 += (o[2 + row] - e) * (o[2 + row] - e);
      norm2 += double{r[7 + row]} * r[7 + row];
    }
    rotate.hold(norm2 > 0 ? std::sqrt(err2 / norm2) / kEps : 0, i);
  }
  std::printf("rotbench_consumer: %zu elements; bounds from %s/trig.md and reference.md\n",
              in.q.size() / 4, doc_dir.c_str());
  bool ok = sin.report();
  ok = atan2.report() && ok;
  ok = rotate.report() && ok;
  if (messages > 0) {
    std::fprintf(stderr, "rotbench_consumer: %d validation messages\n", messages);
    ok = false;
  }
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: rotbench_consumer DOC_DIR (an installed share/doc/rotbench)\n");
    return 2;
  }
  try {
    return run(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotbench_consumer: %s\n", e.what());
    return 1;
  }
}
