// rotbench record kernel frame: main() and the record accessors shared by the kernels of the
// catalogue (src/catalogue/), which map element i's input records to its
// output record: a per-point rotation reads a point and its own rotation, a conversion reads one
// representation and writes another, a chain reads one step and writes the composed rotation.
//
// A kernel defines IN0, IN1 and OUT (scalars per record of each stream; IN1 0 when there is no
// second input), includes this file, and defines `void process(uint i)` with one call into
// shaders/lib. Records are packed arrays of `real` reached by buffer device address, as in
// points.glsl. With REAL_DOUBLE defined, real and the vector and matrix types are the double ones
// and the records are doubles (the kernel then needs shaderFloat64).

#extension GL_EXT_buffer_reference : require

#ifdef REAL_DOUBLE
#define REAL_ALIGN 8
#define real double
#define vec2 dvec2
#define vec3 dvec3
#define vec4 dvec4
#define mat3 dmat3
#define mat4 dmat4
#else
#define REAL_ALIGN 4
#define real float
#endif
#include "rounding.glsl"

#ifdef ROTBENCH_PRECISE
#define PRECISE precise
#endif
#include "rotation.glsl"
#include "composition.glsl"
// The fp64 kernels are the ones that need no sin, cos or atan2 (trig.glsl is float).
#ifndef REAL_DOUBLE
#include "trig.glsl"
#include "conversions.glsl"
#include "maps.glsl"
#include "interpolation.glsl"
#include "fractal.glsl"
#endif

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint POINTS_PER_INVOCATION = 4;

layout(buffer_reference, std430, buffer_reference_align = REAL_ALIGN) readonly buffer Records { real r[]; };
layout(buffer_reference, std430, buffer_reference_align = REAL_ALIGN) writeonly buffer OutRecords { real r[]; };

// Mirrors rotbench::vk::RecordPushConstants (src/vk/pipeline.hpp); 80 bytes.
layout(push_constant, std430) uniform PushConstants {
  // The kernel's parameters (Euler axis order, chain length, ...) as floats; declared as scalars
  // so that REAL_DOUBLE's vec4 does not widen them.
  float params[12];
  Records src[2];  // element i's record of stream s starts at src[s].r[i * IN<s>]
  OutRecords dst;
  uint count;      // elements in this dispatch
} pc;

#ifdef ROTBENCH_COMPUTE_ONLY
// The compute-only build (a roofline's arithmetic bound, docs/reference.md): the same process()
// on each point, but the records are loaded once per invocation, from its first element, and
// each point's inputs are those times 1 + j 2^-20 (j its place in the invocation), so that no
// point's arithmetic is another's; the outputs are summed, and the sum is the one store of the
// invocation. That costs one multiply per input and one add per output scalar beyond the kernel.
real in0_record[IN0];
#if IN1 > 0
real in1_record[IN1];
#endif
real nudge;
real sum;
real in0(uint i, uint k) { return in0_record[k] * nudge; }
#else
real in0(uint i, uint k) { return pc.src[0].r[i * uint(IN0) + k]; }
#endif
vec2 in0_vec2(uint i, uint k) { return vec2(in0(i, k), in0(i, k + 1u)); }
vec3 in0_vec3(uint i, uint k) { return vec3(in0(i, k), in0(i, k + 1u), in0(i, k + 2u)); }
vec4 in0_vec4(uint i, uint k) { return vec4(in0_vec3(i, k), in0(i, k + 3u)); }
mat3 in0_mat3(uint i, uint k) { return mat3(in0_vec3(i, k), in0_vec3(i, k + 3u), in0_vec3(i, k + 6u)); }

#if IN1 > 0
#ifdef ROTBENCH_COMPUTE_ONLY
real in1(uint i, uint k) { return in1_record[k] * nudge; }
#else
real in1(uint i, uint k) { return pc.src[1].r[i * uint(IN1) + k]; }
#endif
vec2 in1_vec2(uint i, uint k) { return vec2(in1(i, k), in1(i, k + 1u)); }
vec3 in1_vec3(uint i, uint k) { return vec3(in1(i, k), in1(i, k + 1u), in1(i, k + 2u)); }
vec4 in1_vec4(uint i, uint k) { return vec4(in1_vec3(i, k), in1(i, k + 3u)); }
mat3 in1_mat3(uint i, uint k) { return mat3(in1_vec3(i, k), in1_vec3(i, k + 3u), in1_vec3(i, k + 6u)); }
#endif

#ifdef ROTBENCH_COMPUTE_ONLY
void out1(uint i, uint k, real v) { sum += v; }
#else
void out1(uint i, uint k, real v) { pc.dst.r[i * uint(OUT) + k] = v; }
#endif
void out2(uint i, vec2 v) {
  out1(i, 0u, v.x);
  out1(i, 1u, v.y);
}
void out3(uint i, vec3 v) {
  out2(i, vec2(v.x, v.y));
  out1(i, 2u, v.z);
}
void out4(uint i, vec4 v) {
  out3(i, vec3(v.x, v.y, v.z));
  out1(i, 3u, v.w);
}
void out_mat3(uint i, mat3 m) {
  for (uint c = 0u; c < 3u; ++c) {
    for (uint r = 0u; r < 3u; ++r) out1(i, 3u * c + r, m[c][r]);
  }
}

// The Euler axis order (a, b, c) of the conversion kernels, as specialization constants (one
// pipeline per convention, runner/record_run.cpp): with the axes known, the compiler indexes the
// axis rotations' matrices and vectors by constants. Read from the push constants, a run-time
// order made llvmpipe index a mat3 through memory (docs/performance.md, "The Euler axis order").
layout(constant_id = 5) const int EULER_A = 0;
layout(constant_id = 6) const int EULER_B = 1;
layout(constant_id = 7) const int EULER_C = 2;
int euler_axis(uint n) { return n == 0u ? EULER_A : (n == 1u ? EULER_B : EULER_C); }

void process(uint i);

// The same traversal as points.glsl: consecutive invocations take consecutive elements.
void main() {
  uint first = gl_WorkGroupID.x * gl_WorkGroupSize.x * POINTS_PER_INVOCATION + gl_LocalInvocationID.x;
#ifdef ROTBENCH_COMPUTE_ONLY
  if (first >= pc.count) return;
  for (uint k = 0u; k < uint(IN0); ++k) in0_record[k] = pc.src[0].r[first * uint(IN0) + k];
#if IN1 > 0
  for (uint k = 0u; k < uint(IN1); ++k) in1_record[k] = pc.src[1].r[first * uint(IN1) + k];
#endif
  sum = real(0);
#endif
  for (uint j = 0u; j < POINTS_PER_INVOCATION; ++j) {
    uint i = first + j * gl_WorkGroupSize.x;
#ifdef ROTBENCH_COMPUTE_ONLY
    nudge = real(1) + real(j) * real(0.00000095367431640625);  // 1 + j 2^-20
#endif
    if (i < pc.count) process(i);
  }
#ifdef ROTBENCH_COMPUTE_ONLY
  pc.dst.r[first] = sum;
#endif
}
