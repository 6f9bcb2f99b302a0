// rotbench point kernel frame: the push constants, the data layouts and main(), shared by every
// kernel in shaders/kernels/. A kernel defines POINT_DIM (2 or 3), includes this file and
// defines `point_t rotate_point(point_t v)` with one call into rotation.glsl.
//
// Buffers are reached through buffer device addresses (GL_EXT_buffer_reference), one base
// address per coordinate, rather than through descriptors: the host splits a large run into
// dispatches that each stay inside one allocation and within maxComputeWorkGroupCount, so no
// binding range limit (maxStorageBufferRange is 128 MiB on lavapipe) or allocation limit
// (maxMemoryAllocationSize, 2 GiB) applies, indices stay 32-bit, and one frame serves the
// interleaved and the planar (soa) layouts alike.

#extension GL_EXT_buffer_reference : require

#define real float
#ifdef ROTBENCH_PRECISE
#define PRECISE precise
#endif
#include "rotation.glsl"

#if POINT_DIM == 3
#define point_t vec3
#elif POINT_DIM == 2
#define point_t vec2
#else
#error "POINT_DIM must be 2 or 3"
#endif

// Specialization constants (src/vk/pipeline.hpp: SpecializationIds):
// workgroup size, points per invocation, floats between consecutive points
// (3D: 4 padded vec4, 3 packed; 2D: 2; soa: 1).
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint POINTS_PER_INVOCATION = 4;
layout(constant_id = 2) const uint POINT_STRIDE = 4;

layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer Source { float f[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) writeonly buffer Destination { float f[]; };

// Mirrors rotbench::vk::PushConstants (src/vk/dispatch.hpp); 104 bytes, within the 128 that
// every Vulkan device offers.
layout(push_constant, std430) uniform PushConstants {
  vec4 params[3];     // the rotation, rounded once to float on the host (src/kernels/)
  Source src[3];      // coordinate c of this dispatch's point i is src[c].f[i * POINT_STRIDE]
  Destination dst[3];
  uint count;         // points in this dispatch
} pc;

point_t rotate_point(point_t v);

// In the padded 3D layout the w lane is copied through, so every byte of the output is written
// and checked.
point_t load_point(uint i) {
  uint a = i * POINT_STRIDE;
#if POINT_DIM == 3
  return vec3(pc.src[0].f[a], pc.src[1].f[a], pc.src[2].f[a]);
#else
  return vec2(pc.src[0].f[a], pc.src[1].f[a]);
#endif
}

void store_point(uint i, point_t v) {
  uint a = i * POINT_STRIDE;
  pc.dst[0].f[a] = v.x;
  pc.dst[1].f[a] = v.y;
#if POINT_DIM == 3
  pc.dst[2].f[a] = v.z;
  if (POINT_STRIDE == 4u) pc.dst[0].f[a + 3u] = pc.src[0].f[a + 3u];
#endif
}

// Invocation l of workgroup g handles points g*W*P + j*W + l, j < P: consecutive invocations touch
// consecutive points on every iteration, which is what both GPU memory coalescing and llvmpipe's
// SIMD lanes (one invocation per lane) want.
void main() {
  uint first = gl_WorkGroupID.x * gl_WorkGroupSize.x * POINTS_PER_INVOCATION + gl_LocalInvocationID.x;
  for (uint j = 0u; j < POINTS_PER_INVOCATION; ++j) {
    uint i = first + j * gl_WorkGroupSize.x;
    if (i < pc.count) store_point(i, rotate_point(load_point(i)));
  }
}
