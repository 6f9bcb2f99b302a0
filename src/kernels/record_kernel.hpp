// A record kernel, the catalogue's kind: it maps each element's input records to one
// output record (shaders/lib/records.glsl). A per-point rotation reads a point and that point's
// own rotation in its natural storage; a conversion reads one representation and writes another;
// an exp/log map, an interpolation, a composition chain and a fractal iteration likewise. Each
// entry of the catalogue (src/catalogue/, one file per group) declares once, with named fields,
// its shader, its float CPU reference (the same shaders/lib function through math/glsl.hpp), its
// inputs and float64 oracle, the scalars it moves, its FLOPs and its error bound; the build reads
// .name, .shader and .defines (cmake/Shaders.cmake), and the benchmark, the tests,
// `rotbench kernels` and docs/reference.md read the rest. Adding a catalogue kernel is its shader,
// its formula in shaders/lib/ if the formula is new, and one entry (with its reference, inputs
// and oracle when new) in its group's file.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <glm/fwd.hpp>

namespace rotbench {

// The kernel's parameters as the shader's push constants hold them (records.glsl: params[12]).
using RecordParams = std::array<float, 12>;

enum class Precision : std::uint8_t { f32, f64 };

constexpr std::string_view to_string(Precision p) { return p == Precision::f64 ? "f64" : "f32"; }

// Host copies of n elements' records, in double. For an f32 kernel every input value is a float
// (rounded once when generated), so the oracle sees exactly what the device reads. `truth` is
// what the rounded inputs were made from (the exact rotation, angle or vector), `truth_size`
// doubles per element, for the oracles that measure against it.
struct Records {
  std::size_t count = 0;
  std::vector<double> in0, in1, truth;
};

// Composition drift of one output rotation (chain kernels): how far it left the group.
struct Drift {
  double scale = 0;          // ||q| - 1|, ||z| - 1|, or max over columns of ||c| - 1| for a matrix
  double orthogonality = 0;  // ||R^T R - I||_F (0 for quaternions and complex numbers)
  double det = 0;            // |det R - 1| (0 likewise)

  // The worst of this and d, figure by figure.
  void include(const Drift& d) {
    scale = std::max(scale, d.scale);
    orthogonality = std::max(orthogonality, d.orthogonality);
    det = std::max(det, d.det);
  }
};

struct RecordKernel {
  std::string_view name{};
  std::string_view group{};  // per_point, conversion, map, interpolation, chain, fractal
  std::string_view formula{};
  std::string_view glsl{};     // the shaders/lib function the kernel calls
  std::string_view shader{};   // its source in shaders/kernels/
  std::string_view defines{};  // preprocessor definitions of its build, space-separated
  Precision precision = Precision::f32;
  int in0 = 0, in1 = 0, out = 0;  // scalars per element in each stream (in1 = 0: no second input)
  int truth_size = 0;
  // Per element, as the formula is written (chains: per step; fractals: per iteration), on its
  // general path (the small-angle and gimbal-lock branches do less): flops counts +, -, *, /
  // and sqrt, each one correctly rounded or nearly so in the precision rules; transcendentals
  // counts the calls of sin, cos and atan2 apart, each a polynomial of 12-25 flops of its own
  // (shaders/lib/trig.glsl). tests/test_declarations.cpp counts the calls in the SPIR-V.
  double flops = 0;
  int transcendentals = 0;
  // Bound on the error against the float64 oracle, in error_unit, for the default parameters:
  // on the largest element error, or on the mean when bound_on_mean (the fractals, where an
  // escape count either matches or does not).
  double error_bound = 0;
  std::string_view error_unit{};
  std::string_view error_bound_why{};
  // Why the bound is more than twice the worst case the search found
  // (results/inputs/worst-cases.json), where it is; empty where it is not.
  std::string_view error_bound_gap{};
  bool bound_on_mean = false;
  RecordParams default_params{};
  // The kernel this one is another build of (a *_builtin kernel: the driver's own atan in place
  // of trig.glsl's), or empty; its CPU reference is that kernel's.
  std::string_view variant_of{};
  // Its params 0-2 are an Euler axis order (XYZ by default): the tests run all 24 conventions.
  bool euler_order = false;
  // The worst-case search (bench/search/worst_case.cpp) may step in0 (in1) by ulps: any float there
  // is an input of the kernel's domain, which the oracle reads as it is (a point, angles, a vector,
  // an interpolation parameter).
  bool steppable_in0 = false;
  bool steppable_in1 = false;
  // For a kernel whose element is made from one exact rotation, its truth: appends to r the
  // streams that the rotation q makes (in0, or a per-point kernel's in1) and q as the truth, as
  // .inputs makes them, so that the search can turn the truth by a few 2^-24 rad and make the
  // element again (the caller counts it). nullptr for the others.
  void (*record_of_rotation)(const glm::dquat& q, Records& r) = nullptr;
  // n elements of seeded inputs, the hard cases first.
  Records (*inputs)(std::size_t n, const RecordParams& params, std::uint64_t seed) = nullptr;
  // Element by element, the float (or double) CPU reference: in0, in1 -> out.
  void (*reference)(const RecordParams& params, const double* in0, const double* in1,
                    double* out) = nullptr;
  // The same reference on the worst conformant driver the search emulates (math/rules_float.hpp:
  // division, sqrt and inversesqrt displaced as far as the precision rules allow, each way the
  // math::Adversary picks), for a kernel whose shader has such an operation; nullptr for the
  // others, where it would be the reference itself.
  void (*rules_reference)(const RecordParams& params, const double* in0, const double* in1,
                          double* out) = nullptr;
  // The error of one output record against the float64 oracle, in error_unit.
  double (*error)(const RecordParams& params, const double* in0, const double* in1,
                  const double* truth, const double* out) = nullptr;
  Drift (*drift)(const double* out) = nullptr;  // chain kernels only

  std::size_t scalar_bytes() const { return precision == Precision::f64 ? 8 : 4; }
  // Bytes read and written per element.
  std::size_t bytes_per_element() const {
    return static_cast<std::size_t>(in0 + in1 + out) * scalar_bytes();
  }
  std::span<const std::uint32_t> spirv() const;  // kernels/spirv.hpp
  // The compute-only build (shaders/lib/records.glsl, ROTBENCH_COMPUTE_ONLY): the roofline's
  // arithmetic bound.
  std::span<const std::uint32_t> compute_only_spirv() const;
};

}  // namespace rotbench
