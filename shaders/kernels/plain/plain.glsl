// A plain compute shader for a point kernel, written the obvious way a new Vulkan user would
// write it: the reference that rotbench's own frame (shaders/lib/points.glsl) must not lose to
// in the same layout, on the same driver (the suite's gpu_plain family, `rotbench run --plain`).
// It shares nothing with that frame but the binding numbers and push-constant offsets the host
// binds, and the kernel's formula from shaders/lib:
// - two storage buffers bound by descriptor, typed as the layout's points: `vec4 p[]` for
//   padded points, `float f[]` three to a point for packed ones, one `float f[]` per coordinate
//   plane for soa (the host binds each dispatch's first point at element 0);
// - each invocation takes POINTS_PER_INVOCATION points, strided by the workgroup size, and
//   rotates each by one call of plain_transform, which the kernel defines.
// POINT_STRIDE (4 padded, 3 packed, 1 soa) is a specialization constant, so each pipeline keeps
// the one branch of its layout.

#define real float
#include "rotation.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint POINTS_PER_INVOCATION = 4;
layout(constant_id = 2) const uint POINT_STRIDE = 4;

layout(set = 0, binding = 0, std430) readonly buffer PaddedIn { vec4 p[]; } padded_in;
layout(set = 0, binding = 1, std430) writeonly buffer PaddedOut { vec4 p[]; } padded_out;
layout(set = 0, binding = 0, std430) readonly buffer PackedIn { float f[]; } packed_in;
layout(set = 0, binding = 1, std430) writeonly buffer PackedOut { float f[]; } packed_out;
layout(set = 0, binding = 0, std430) readonly buffer PlaneIn { float f[]; } plane_in[3];
layout(set = 0, binding = 1, std430) writeonly buffer PlaneOut { float f[]; } plane_out[3];

// The rotation the host pushes (a quaternion for quat_fast), and the dispatch's point count, at
// the offsets of rotbench's push constants (src/vk/pipeline.hpp: PushConstants).
layout(push_constant, std430) uniform Push {
  vec4 q;
  layout(offset = 112) uint count;
} pc;

vec3 plain_transform(vec3 v);

void main() {
  uint first = gl_WorkGroupID.x * gl_WorkGroupSize.x * POINTS_PER_INVOCATION + gl_LocalInvocationID.x;
  for (uint j = 0u; j < POINTS_PER_INVOCATION; ++j) {
    uint i = first + j * gl_WorkGroupSize.x;
    if (i >= pc.count) return;
    if (POINT_STRIDE == 4u) {
      vec4 p = padded_in.p[i];
      padded_out.p[i] = vec4(plain_transform(p.xyz), p.w);
    } else if (POINT_STRIDE == 3u) {
      vec3 r = plain_transform(vec3(packed_in.f[3u * i], packed_in.f[3u * i + 1u], packed_in.f[3u * i + 2u]));
      packed_out.f[3u * i] = r.x;
      packed_out.f[3u * i + 1u] = r.y;
      packed_out.f[3u * i + 2u] = r.z;
    } else {
      vec3 r = plain_transform(vec3(plane_in[0].f[i], plane_in[1].f[i], plane_in[2].f[i]));
      plane_out[0].f[i] = r.x;
      plane_out[1].f[i] = r.y;
      plane_out[2].f[i] = r.z;
    }
  }
}
