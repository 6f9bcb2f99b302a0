// rotbench reduction kernel frame: main() of the kernels that combine many rotations into one sum
// (the means: means.glsl, src/means/). Each invocation adds the terms of POINTS_PER_INVOCATION
// rotations in its accumulator, the workgroup adds its invocations' accumulators, and its first
// invocation stores the workgroup's partial sum; the host adds the partials in double
// (src/means/reduction_run.cpp). Two device passes would save the host that read: 1/1024 of the
// input's bytes for the Karcher step, 10/4096 for the chordal sum.
//
// A kernel defines SUM_SIZE (scalars of its term), includes this file, and defines
// `void add_term(uint i, vec4 q, float w)`, which calls accumulate(k, value) for k < SUM_SIZE.
// Rotations are packed vec4 (x, y, z, w) floats, weights one float each (1 for all when the run
// has none), reached by buffer device address.
//
// Builds (src/means/reductions.cpp): the workgroup's sum by subgroupAdd and one shared slot per
// subgroup; with ROTBENCH_REDUCE_SHARED by a tree over shared memory alone, which needs no
// subgroup operations; with ROTBENCH_REDUCE_PER_SUBGROUP no workgroup sum at all: each subgroup
// stores its subgroupAdd as its own partial (partial g of workgroup w at w gl_NumSubgroups + g),
// with no barrier and more partials for the host to add; the accumulators in float, or with
// ROTBENCH_ACCUMULATE_DOUBLE in double (shaderFloat64).

#extension GL_EXT_buffer_reference : require
#extension GL_EXT_control_flow_attributes : require
#ifndef ROTBENCH_REDUCE_SHARED
#extension GL_KHR_shader_subgroup_arithmetic : require
#endif

#define real float
#ifdef ROTBENCH_ACCUMULATE_DOUBLE
#define acc double
#else
#define acc float
#endif
#include "rounding.glsl"
#define PRECISE
#include "rotation.glsl"
#include "trig.glsl"
#include "maps.glsl"
#include "means.glsl"

// 256 invocations of 4 rotations, the records' shape (runner/kernel_run.hpp, default_variant: 16
// per invocation is slower on lavapipe); a fixed size, so that the shared array is.
#define WORKGROUP_SIZE 256
layout(local_size_x = WORKGROUP_SIZE) in;
layout(constant_id = 1) const uint POINTS_PER_INVOCATION = 4;

layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer Floats { float f[]; };
#ifdef ROTBENCH_ACCUMULATE_DOUBLE
layout(buffer_reference, std430, buffer_reference_align = 8) writeonly buffer Partials { acc p[]; };
#else
layout(buffer_reference, std430, buffer_reference_align = 4) writeonly buffer Partials { acc p[]; };
#endif

// Mirrors rotbench::means::ReductionPushConstants (src/means/reduction_run.cpp); 56 bytes.
layout(push_constant, std430) uniform PushConstants {
  float params[4];   // the Karcher step's mu (x, y, z, w)
  Floats rotations;  // rotation i at rotations.f[4 i]
  Floats weights;    // w_i, when weighted
  Partials partials; // workgroup g's sum at partials.p[SUM_SIZE g]
  uint count;        // rotations in this dispatch
  uint weighted;     // 0: every weight is 1
} pc;

acc sums[SUM_SIZE];
void accumulate(uint k, real v) { sums[k] += acc(v); }

void add_term(uint i, vec4 q, real w);

#ifndef ROTBENCH_REDUCE_PER_SUBGROUP
// The shared tree's slot per invocation, or the subgroup sum's per subgroup (gl_NumSubgroups).
shared acc slots[WORKGROUP_SIZE * SUM_SIZE];
#endif

void main() {
  [[unroll]] for (uint k = 0u; k < uint(SUM_SIZE); ++k) sums[k] = acc(0);
  uint first = gl_WorkGroupID.x * gl_WorkGroupSize.x * POINTS_PER_INVOCATION + gl_LocalInvocationID.x;
  for (uint j = 0u; j < POINTS_PER_INVOCATION; ++j) {
    uint i = first + j * gl_WorkGroupSize.x;
    if (i < pc.count) {
      vec4 q = vec4(pc.rotations.f[4u * i], pc.rotations.f[4u * i + 1u],
                    pc.rotations.f[4u * i + 2u], pc.rotations.f[4u * i + 3u]);
      add_term(i, q, pc.weighted != 0u ? pc.weights.f[i] : real(1));
    }
  }
  uint lid = gl_LocalInvocationID.x;
#ifdef ROTBENCH_REDUCE_SHARED
  [[unroll]] for (uint k = 0u; k < uint(SUM_SIZE); ++k) slots[lid * uint(SUM_SIZE) + k] = sums[k];
  barrier();
  for (uint s = gl_WorkGroupSize.x / 2u; s > 0u; s >>= 1u) {
    if (lid < s) {
      [[unroll]] for (uint k = 0u; k < uint(SUM_SIZE); ++k)
        slots[lid * uint(SUM_SIZE) + k] += slots[(lid + s) * uint(SUM_SIZE) + k];
    }
    barrier();
  }
  if (lid == 0u) {
    [[unroll]] for (uint k = 0u; k < uint(SUM_SIZE); ++k)
      pc.partials.p[gl_WorkGroupID.x * uint(SUM_SIZE) + k] = slots[k];
  }
#elif defined(ROTBENCH_REDUCE_PER_SUBGROUP)
  uint partial = gl_WorkGroupID.x * gl_NumSubgroups + gl_SubgroupID;
  [[unroll]] for (uint k = 0u; k < uint(SUM_SIZE); ++k) {
    acc s = subgroupAdd(sums[k]);
    if (subgroupElect()) pc.partials.p[partial * uint(SUM_SIZE) + k] = s;
  }
#else
  [[unroll]] for (uint k = 0u; k < uint(SUM_SIZE); ++k) {
    acc s = subgroupAdd(sums[k]);
    if (subgroupElect()) slots[gl_SubgroupID * uint(SUM_SIZE) + k] = s;
  }
  barrier();
  if (lid == 0u) {
    [[unroll]] for (uint k = 0u; k < uint(SUM_SIZE); ++k) {
      acc s = acc(0);
      for (uint g = 0u; g < gl_NumSubgroups; ++g) s += slots[g * uint(SUM_SIZE) + k];
      pc.partials.p[gl_WorkGroupID.x * uint(SUM_SIZE) + k] = s;
    }
  }
#endif
}
