// The kernel table: the one declaration of every rotbench kernel. The benchmark, the tests, the
// accuracy checks and the report all read it; adding a kernel is one shader in shaders/kernels/,
// one rotbench_point_shader() line in CMakeLists.txt (every build) and one row in
// kernel.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kernels/layout.hpp"

namespace rotbench {

// The rotation as the kernel reads it: three vec4 of push constants, built on the host in double
// and rounded once to float, so shaders only multiply and add (GLSL sin/cos are only specified
// to 2^-11 absolute and are no reference).
using RotationParams = std::array<glm::vec4, 3>;

struct StridedArrays;  // kernels/batch.hpp

// How a point kernel's shader reaches its buffers (shaders/lib/points.glsl): one build each.
// subgroup_uniform: device addresses, each one the same in every lane of a subgroup.
enum class Addressing : std::uint8_t { device_address, descriptors, subgroup_uniform };
inline constexpr std::array kAddressings{Addressing::device_address, Addressing::descriptors,
                                         Addressing::subgroup_uniform};

// One build of a point kernel's shader: how it reaches its buffers and how it stores coordinates.
struct PointBuild {
  Addressing addressing;
  StorageFormat storage;
};
// Every build cmake/Shaders.cmake makes (rotbench_point_shader): each addressing over float32,
// and float16 storage over device addresses only.
inline constexpr std::array kPointBuilds{
    PointBuild{Addressing::device_address, StorageFormat::float32},
    PointBuild{Addressing::descriptors, StorageFormat::float32},
    PointBuild{Addressing::subgroup_uniform, StorageFormat::float32},
    PointBuild{Addressing::device_address, StorageFormat::float16}};
bool is_built(Addressing addressing, StorageFormat storage);

// The SPIR-V of every build of a point kernel's shader.
struct PointShaders {
  std::span<const std::uint32_t> device_address;
  std::span<const std::uint32_t> descriptors;
  std::span<const std::uint32_t> subgroup_uniform;
  std::span<const std::uint32_t> float16;  // device addresses, float16 storage

  // The build a run in this addressing and storage format uses: one of kPointBuilds, which
  // check_build() makes sure of before this is asked.
  std::span<const std::uint32_t> build(Addressing a, StorageFormat format) const {
    if (format == StorageFormat::float16) return float16;
    switch (a) {
      case Addressing::descriptors:
        return descriptors;
      case Addressing::subgroup_uniform:
        return subgroup_uniform;
      case Addressing::device_address:
        break;
    }
    return device_address;
  }
};

struct Kernel {
  std::string_view name;
  int dim;                   // 3: points are vec3; 2: vec2 (the oracle sees (x, y, 0))
  std::string_view formula;  // as the lecture writes it
  std::string_view glsl;     // the rotation.glsl function the kernel calls
  PointShaders spirv;
  int flops_per_point;  // as the formula is written: mul, add and sub each count one
  // Bound on max |out - oracle| / (eps |v|), eps = 2^-23, for every finite input with no
  // intermediate overflow or underflow; error_bound_why gives the derivation.
  double error_bound_eps;
  std::string_view error_bound_why;
  // The bound over a point array in this storage format. float16: the float error b on float16
  // inputs (exact in float) plus the one narrowing of each output coordinate, which Vulkan lets
  // round to either neighbour (fundamentals-fp-conversion): under one float16 ulp, 2^-10 |o_c|
  // when o_c is normal and 2^-24 below, so |e| < 2^-10 |o| + sqrt(3) 2^-24 with
  // |o| <= (1 + b eps) |v|. Over eps |v|, for |v| >= kFloat16MinLength = 2^-6:
  // b + 2^13 (1 + b eps) + sqrt(3) 2^5. The copy kernels move float16 values exactly.
  double error_bound_for(StorageFormat format) const;
  RotationParams (*params)(const glm::dquat& rotation);
  // The float CPU reference: the kernel's own formula (rotation.glsl through math/glsl.hpp).
  glm::vec3 (*reference)(const RotationParams& params, const glm::vec3& v);
  // The same reference over whole arrays, points [begin, end) (kernels/batch.hpp).
  void (*batch)(const RotationParams& params, const StridedArrays& arrays, std::size_t begin,
                std::size_t end, int dim);

  bool is_copy() const { return flops_per_point == 0; }
  // What the oracle applies: the case's rotation, or the identity for the copy kernels.
  glm::dquat oracle_rotation(const glm::dquat& rotation) const {
    return is_copy() ? glm::dquat(1, 0, 0, 0) : rotation;
  }
};

std::string_view to_string(Addressing addressing);  // device-address, descriptors, subgroup-uniform
std::optional<Addressing> parse_addressing(std::string_view name);

std::span<const Kernel> kernels();
// nullptr when no kernel has that name.
const Kernel* find_kernel(std::string_view name);
// The copy kernel that moves the same bytes: the ceiling this kernel is measured against.
const Kernel& ceiling_of(const Kernel& kernel);

}  // namespace rotbench
