// rotbench point kernel frame: the push constants, the data layouts and main(), shared by every
// point kernel in shaders/kernels/. A kernel defines POINT_DIM (2 or 3), includes this file and
// defines `point_t rotate_point(point_t v)` with one call into rotation.glsl.
//
// Buffers are reached in one of three ways, one build each (cmake/Shaders.cmake builds every
// point kernel of src/kernels/point_kernels.cpp in each), so their cost can be measured
// (results/archive/levers/NOTES.md):
// - by default through buffer device addresses (GL_EXT_buffer_reference), one base address per
//   coordinate: the host splits a large run into dispatches that each stay inside one
//   allocation and within maxComputeWorkGroupCount, so no binding range limit
//   (maxStorageBufferRange is 128 MiB on lavapipe) or allocation limit
//   (maxMemoryAllocationSize, 2 GiB) applies, indices stay 32-bit, and one frame serves the
//   interleaved and the planar (soa) layouts alike;
// - with ROTBENCH_DESCRIPTORS through storage-buffer descriptors, src[c] and dst[c] bound per
//   dispatch at its first point (one plane per coordinate in soa, one buffer for the
//   interleaved layouts); dispatches then also stay within maxStorageBufferRange;
// - with ROTBENCH_SUBGROUP_UNIFORM through device addresses that are the same in every lane of a
//   subgroup: each subgroup reads its SUBGROUP_SIZE points one after another, every lane reading
//   each, lane k keeps the k-th, and the results come back to every lane through
//   subgroupShuffle to be written the same way. A driver that loads a lane-uniform address
//   once turns the per-lane gathers and scatters into scalar accesses to consecutive
//   addresses, which a backend can merge into vector loads and stores; one that does not pays
//   SUBGROUP_SIZE times the gathers, as gallivm does (it loads once only addresses built from
//   constants and push constants: docs/performance.md).
// - with ROTBENCH_VECTOR_DESCRIPTORS through the same descriptors, typed as one vector per point
//   in the interleaved layouts: a vec4 load and store per padded point, a vec3 per packed point
//   (scalar block layout: a 12-byte stride), a vec2 per 2D point; soa keeps its scalar planes.
//   llvmpipe loads a typed vector from a descriptor as one contiguous access per lane where it
//   gathers the scalars of the other builds (docs/performance.md).
// ROTBENCH_FLOAT16, with device addresses, stores every coordinate as float16_t
// (GL_EXT_shader_16bit_storage, storageBuffer16BitAccess): half the bytes per point of every
// layout. Each coordinate is widened to float on load, the rotation runs in float, and its result
// is narrowed once at the store (src/kernels/kernel.hpp: error_bound_for).

#extension GL_EXT_buffer_reference : require
#extension GL_EXT_control_flow_attributes : require
#include "rounding.glsl"
#ifdef ROTBENCH_VECTOR_DESCRIPTORS
#define ROTBENCH_DESCRIPTORS
#extension GL_EXT_scalar_block_layout : require
#endif
#ifdef ROTBENCH_FLOAT16
#if defined(ROTBENCH_DESCRIPTORS) || defined(ROTBENCH_SUBGROUP_UNIFORM)
#error "float16 storage is built with device addresses only"
#endif
#extension GL_EXT_shader_16bit_storage : require
#define element_t float16_t
#define ELEMENT_ALIGN 2
#else
#define element_t float
#define ELEMENT_ALIGN 4
#endif
#ifdef ROTBENCH_SUBGROUP_UNIFORM
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_shuffle : require
#endif

#define real float
#ifdef ROTBENCH_PRECISE
#define PRECISE precise
#endif
#include "rotation.glsl"

#if POINT_DIM == 3
#define point_t vec3
#define point_mask_t bvec3
#elif POINT_DIM == 2
#define point_t vec2
#define point_mask_t bvec2
#else
#error "POINT_DIM must be 2 or 3"
#endif

// Specialization constants (src/vk/pipeline.hpp: Specialization): workgroup size, points per
// invocation, floats between consecutive points (3D: 4 padded vec4, 3 packed; 2D: 2; soa: 1),
// and the device's subgroup size (read by the subgroup-uniform build, whose pipeline requires
// full subgroups of that size).
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint POINTS_PER_INVOCATION = 4;
layout(constant_id = 2) const uint POINT_STRIDE = 4;
layout(constant_id = 3) const uint SUBGROUP_SIZE = 8;

layout(buffer_reference, std430, buffer_reference_align = ELEMENT_ALIGN) readonly buffer Source { element_t f[]; };
layout(buffer_reference, std430, buffer_reference_align = ELEMENT_ALIGN) writeonly buffer Destination { element_t f[]; };
#ifdef ROTBENCH_DESCRIPTORS
layout(set = 0, binding = 0, std430) readonly buffer SourceBinding { float f[]; } src_binding[3];
layout(set = 0, binding = 1, std430) writeonly buffer DestinationBinding { float f[]; } dst_binding[3];
#endif
#ifdef ROTBENCH_VECTOR_DESCRIPTORS
// The interleaved layouts' first binding again, as vectors: element k is point k of the dispatch.
#if POINT_DIM == 3
layout(set = 0, binding = 0, std430) readonly buffer SourceVec4 { vec4 v[]; } src_vec4;
layout(set = 0, binding = 1, std430) writeonly buffer DestinationVec4 { vec4 v[]; } dst_vec4;
layout(set = 0, binding = 0, scalar) readonly buffer SourceVec3 { vec3 v[]; } src_vec3;
layout(set = 0, binding = 1, scalar) writeonly buffer DestinationVec3 { vec3 v[]; } dst_vec3;
#else
layout(set = 0, binding = 0, std430) readonly buffer SourceVec2 { vec2 v[]; } src_vec2;
layout(set = 0, binding = 1, std430) writeonly buffer DestinationVec2 { vec2 v[]; } dst_vec2;
#endif
#endif

// Mirrors rotbench::vk::PushConstants (src/vk/pipeline.hpp); 120 bytes, within the 128 that
// every Vulkan device offers.
layout(push_constant, std430) uniform PushConstants {
  vec4 params[4];     // the transform, rounded once to float on the host (src/kernels/)
  Source src[3];      // coordinate c of this dispatch's point i is src[c].f[i * POINT_STRIDE]
  Destination dst[3];
  uint count;         // points in this dispatch
} pc;

point_t rotate_point(point_t v);

// Element k of coordinate c's array, c a literal (descriptor arrays take constant indices). The
// device-address arrays start at coordinate c of the dispatch's first point; the bound ones at
// its plane (soa: POINT_STRIDE 1) or at the point itself (interleaved: coordinate c at k + c).
#ifdef ROTBENCH_DESCRIPTORS
#define SRC(c, k) (POINT_STRIDE == 1u ? src_binding[c].f[k] : src_binding[0].f[(k) + (c)])
#define STORE(c, k, x) \
  { if (POINT_STRIDE == 1u) dst_binding[c].f[k] = (x); else dst_binding[0].f[(k) + (c)] = (x); }
#else
#define SRC(c, k) float(pc.src[c].f[k])
#define STORE(c, k, x) pc.dst[c].f[k] = element_t(x)
#endif

// In the padded 3D layout the w lane is copied through, so every byte of the output is written
// and checked. It is read with the point, so that the vector build loads each vec4 once.
point_t load_point(uint i, out float w) {
  uint a = i * POINT_STRIDE;
  w = 0.0;
#ifdef ROTBENCH_VECTOR_DESCRIPTORS
#if POINT_DIM == 3
  if (POINT_STRIDE == 4u) {
    vec4 p = src_vec4.v[i];
    w = p.w;
    return p.xyz;
  }
  if (POINT_STRIDE == 3u) return src_vec3.v[i];
#else
  if (POINT_STRIDE == 2u) return src_vec2.v[i];
#endif
#endif
#if POINT_DIM == 3
  if (POINT_STRIDE == 4u) w = SRC(0, a + 3u);
  return vec3(SRC(0, a), SRC(1, a), SRC(2, a));
#else
  return vec2(SRC(0, a), SRC(1, a));
#endif
}

void store_point(uint i, point_t v, float w) {
  uint a = i * POINT_STRIDE;
#ifdef ROTBENCH_VECTOR_DESCRIPTORS
#if POINT_DIM == 3
  if (POINT_STRIDE == 4u) {
    dst_vec4.v[i] = vec4(v, w);
    return;
  }
  if (POINT_STRIDE == 3u) {
    dst_vec3.v[i] = v;
    return;
  }
#else
  if (POINT_STRIDE == 2u) {
    dst_vec2.v[i] = v;
    return;
  }
#endif
#endif
  STORE(0, a, v.x);
  STORE(1, a, v.y);
#if POINT_DIM == 3
  STORE(2, a, v.z);
  if (POINT_STRIDE == 4u) STORE(0, a + 3u, w);
#endif
}

#ifndef ROTBENCH_SUBGROUP_UNIFORM
// Invocation l of workgroup g handles points g*W*P + j*W + l, j < P: consecutive invocations touch
// consecutive points on every iteration, which is what both GPU memory coalescing and llvmpipe's
// SIMD lanes (one invocation per lane) want. A lane past the end leaves the loop (its later
// points lie further past it) rather than running each remaining iteration under a mask, and
// the loop is unrolled by request, since a loop with that second exit is not unrolled by
// itself on every lavapipe. Both against the loop with a guarded body: docs/performance.md,
// "Against a plain shader".
void main() {
  uint first = gl_WorkGroupID.x * gl_WorkGroupSize.x * POINTS_PER_INVOCATION + gl_LocalInvocationID.x;
  [[unroll]] for (uint j = 0u; j < POINTS_PER_INVOCATION; ++j) {
    uint i = first + j * gl_WorkGroupSize.x;
    if (i >= pc.count) break;
    float w;
    point_t v = load_point(i, w);
    store_point(i, rotate_point(v), w);
  }
}
#else
// Subgroup s of workgroup g handles points g*W*P + j*W + s*S + k, k < S (S = SUBGROUP_SIZE), on
// iteration j: the same points as above, each addressed by all S lanes at once. The host requires
// full subgroups and W a multiple of S, so the W / S subgroups cover each W points once.
void main() {
  uint first = gl_WorkGroupID.x * gl_WorkGroupSize.x * POINTS_PER_INVOCATION + gl_SubgroupID * SUBGROUP_SIZE;
  for (uint j = 0u; j < POINTS_PER_INVOCATION; ++j) {
    uint base = first + j * gl_WorkGroupSize.x;
    point_t v = point_t(0);
    float w = 0.0;
    for (uint k = 0u; k < SUBGROUP_SIZE; ++k) {
      if (base + k < pc.count) {
        float wk;
        point_t vk = load_point(base + k, wk);
        bool mine = gl_SubgroupInvocationID == k;
        v = mix(v, vk, point_mask_t(mine));
        w = mine ? wk : w;
      }
    }
    point_t r = rotate_point(v);
    for (uint k = 0u; k < SUBGROUP_SIZE; ++k) {
      point_t rk = subgroupShuffle(r, k);
      float wk = subgroupShuffle(w, k);
      if (base + k < pc.count) store_point(base + k, rk, wk);
    }
  }
}
#endif
