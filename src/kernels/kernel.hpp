// A point kernel: one uniform transform applied to every point of an array. The table in
// point_kernels.cpp declares each once, with named fields: the build reads .name, .shader and
// .defines (cmake/Shaders.cmake), and the benchmark, the tests, the gate, `rotbench kernels`
// and docs/reference.md read the rest. Adding a point kernel is its shader in shaders/kernels/,
// its formula in shaders/lib/ if the formula is new, and one entry in point_kernels.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kernels/layout.hpp"

namespace rotbench {

// The kernel's parameters as the point frame's push constants hold them (shaders/lib/points.glsl:
// params[4]): built on the host in double and rounded once to float, so shaders only multiply and
// add (GLSL sin/cos are only specified to 2^-11 absolute and are no reference).
using PointParams = std::array<glm::vec4, 4>;

// What a case applies to its points: a rotation, and a translation that only a translating kernel
// (mat4) adds.
struct Transform {
  glm::dquat rotation{1, 0, 0, 0};
  glm::dvec3 translation{0};
};

struct StridedArrays;  // kernels/batch.hpp

// How a kernel receives the case's transform in its push constants: one of the built-in
// encodings, which a kernel declaration file names in its `params` field ("quaternion").
struct ParamsEncoding {
  std::string_view name{};
  int dim = 0;                // the points it transforms (2: rotations about z); 0: either
  std::string_view layout{};  // what params[] holds, for `rotbench kernels` and docs/
  PointParams (*encode)(const Transform& transform) = nullptr;
  bool translates = false;  // adds the case's translation (mat4: v' = M (v, 1))
};
// The encodings by the names a declaration file uses (kernels/params_encodings.cpp).
namespace encodings {
extern const ParamsEncoding none, mat3, mat4, quaternion, axis_angle, mat2, unit_complex;
}  // namespace encodings
std::span<const ParamsEncoding* const> params_encodings();
// nullptr when no encoding has that name.
const ParamsEncoding* find_params_encoding(std::string_view name);

// How a point kernel's shader reaches its buffers (shaders/lib/points.glsl): one build each.
// subgroup_uniform: device addresses, each one the same in every lane of a subgroup.
// vector_descriptors: the descriptors' buffers typed as one vector per point (vec4 padded, vec3
// packed, vec2 in 2D; soa keeps its scalar planes).
enum class Addressing : std::uint8_t {
  device_address,
  descriptors,
  subgroup_uniform,
  vector_descriptors
};
inline constexpr std::array kAddressings{Addressing::device_address, Addressing::descriptors,
                                         Addressing::subgroup_uniform,
                                         Addressing::vector_descriptors};
// Whether the build's buffers are bound as storage-buffer descriptors, per dispatch.
constexpr bool uses_descriptors(Addressing a) {
  return a == Addressing::descriptors || a == Addressing::vector_descriptors;
}

// One build of a point kernel's shader: how it reaches its buffers and how it stores coordinates.
struct PointBuild {
  Addressing addressing;
  StorageFormat storage;
};
// Every build cmake/Shaders.cmake makes of a point kernel: each addressing over float32, and
// float16 storage over device addresses only.
inline constexpr std::array kPointBuilds{
    PointBuild{Addressing::device_address, StorageFormat::float32},
    PointBuild{Addressing::descriptors, StorageFormat::float32},
    PointBuild{Addressing::subgroup_uniform, StorageFormat::float32},
    PointBuild{Addressing::vector_descriptors, StorageFormat::float32},
    PointBuild{Addressing::device_address, StorageFormat::float16}};
bool is_built(Addressing addressing, StorageFormat storage);
// A build's SPIR-V name: the kernel's, then '_' and the build's storage format or addressing
// ('-' as '_') unless it is the first build: quat_fast, quat_fast_descriptors, quat_fast_float16.
std::string spirv_name(std::string_view kernel, const PointBuild& build);
// The definition that makes that build of a kernel's shader (shaders/lib/points.glsl), as
// cmake/Shaders.cmake derives it from the same name: ROTBENCH_DESCRIPTORS; empty for the first.
std::string build_define(const PointBuild& build);

struct PointKernel {
  std::string_view name{};
  int dim = 3;                 // 3: points are vec3; 2: vec2 (the oracle sees (x, y, 0))
  std::string_view formula{};  // as the lecture writes it
  std::string_view glsl{};     // the shaders/lib function the kernel calls
  std::string_view shader{};   // its source in shaders/kernels/
  std::string_view defines{};  // preprocessor definitions of its build, space-separated
  // An independent plain shader for the same work (shaders/kernels/plain/, built as
  // <name>_plain), or empty: descriptor-bound arrays typed as the layout's points and the
  // kernel's formula from shaders/lib, written the obvious way. The suite runs it as the
  // gpu_plain family (`rotbench run --plain`), the reference rotbench's frame must not lose to.
  std::string_view plain_shader{};
  int flops_per_point = 0;  // as the formula is written: mul, add and sub each count one
  // Bound on max |out - oracle| / (eps (|v| + |t|)), eps = 2^-23, t the translation (0 but for a
  // translating kernel), for every finite input with no intermediate overflow or underflow;
  // error_bound_why gives the derivation, and error_bound_gap why the bound is more than twice
  // the worst case the search found (results/inputs/worst-cases.json), where it is.
  double error_bound_eps = 0;
  std::string_view error_bound_why{};
  std::string_view error_bound_gap{};
  const ParamsEncoding* params = nullptr;
  // The float CPU reference: the kernel's own formula (shaders/lib through math/glsl.hpp).
  glm::vec3 (*reference)(const PointParams& params, const glm::vec3& v) = nullptr;
  // The same reference over whole arrays, points [begin, end) (kernels/batch.hpp).
  void (*batch)(const PointParams& params, const StridedArrays& arrays, std::size_t begin,
                std::size_t end, int dim) = nullptr;
  // A build of another kernel that answers one question the tests check (quat_fast_precise:
  // does the driver rewrite quat_fast's arithmetic?): not measured by the gate and the reports.
  bool diagnostic = false;

  // A kernel a declaration file brought (`--kernel-file`, declared/kernel_file.hpp): compiled at
  // run time, with no CPU reference; without a bound its error is measured, not judged.
  std::string_view declaration{};
  bool has_error_bound = true;

  bool is_copy() const { return flops_per_point == 0; }
  bool is_declared() const { return !declaration.empty(); }
  bool translates() const { return params->translates; }
  PointParams encode(const Transform& transform) const { return params->encode(transform); }
  // The bound over a point array in this storage format. float16: the float error b on float16
  // inputs (exact in float) plus the one narrowing of each output coordinate, which Vulkan lets
  // round to either neighbour (fundamentals-fp-conversion): under one float16 ulp, 2^-10 |o_c|
  // when o_c is normal and 2^-24 below, so |e| < 2^-10 |o| + sqrt(3) 2^-24 with
  // |o| <= (1 + b eps)(|v| + |t|). Over eps (|v| + |t|), for |v| + |t| >= kFloat16MinLength =
  // 2^-6: b + 2^13 (1 + b eps) + sqrt(3) 2^5. The copy kernels move float16 values exactly.
  double error_bound_for(StorageFormat format) const;
  // What the oracle applies: the case's transform; the identity for the copy kernels, and no
  // translation for a kernel that does not translate.
  Transform oracle_transform(const Transform& t) const {
    if (is_copy()) return {};
    return {t.rotation, translates() ? t.translation : glm::dvec3(0)};
  }
  // The SPIR-V of one of its builds (kPointBuilds), which check_build() makes sure of first.
  std::span<const std::uint32_t> spirv(Addressing addressing, StorageFormat storage) const;
  // The SPIR-V of its plain shader (plain_shader not empty).
  std::span<const std::uint32_t> plain_spirv() const;
};

std::string_view to_string(Addressing addressing);  // device-address, descriptors, subgroup-uniform
std::optional<Addressing> parse_addressing(std::string_view name);

// The built-in kernels in table order, then those add_kernel() added.
std::span<const PointKernel> kernels();
// nullptr when no kernel has that name.
const PointKernel* find_kernel(std::string_view name);
// Appends a declared kernel to kernels(); no kernel moves (room for 64 is made once).
void add_kernel(const PointKernel& kernel);
// The copy kernel that moves the same bytes: the ceiling this kernel is measured against.
const PointKernel& ceiling_of(const PointKernel& kernel);

}  // namespace rotbench
