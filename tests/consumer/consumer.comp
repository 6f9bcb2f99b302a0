#version 460
// Calls three functions of rotbench's GLSL library, found through rotbench::glsl, for each
// element i: portable_sin(x), portable_atan2(y, x) and quat_rotate_fast(q, v). Inputs are
// records of 10 floats (x; y, x; q as x, y, z, w; v), outputs of 5 (sin; atan2; v').
#extension GL_GOOGLE_include_directive : require
// The library is written over `real` (rotation.glsl), float here; rounding.glsl declares the
// round-to-nearest its bounds assume.
#define real float
#include "rounding.glsl"
#include "rotation.glsl"
#include "trig.glsl"

layout(local_size_x = 64) in;
layout(set = 0, binding = 0, std430) readonly buffer Inputs { float r[]; } inputs;
layout(set = 0, binding = 1, std430) writeonly buffer Outputs { float r[]; } outputs;
layout(push_constant, std430) uniform Count { uint n; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  uint a = 10u * i;
  uint b = 5u * i;
  outputs.r[b] = portable_sin(inputs.r[a]);
  outputs.r[b + 1u] = portable_atan2(inputs.r[a + 1u], inputs.r[a + 2u]);
  vec4 q = vec4(inputs.r[a + 3u], inputs.r[a + 4u], inputs.r[a + 5u], inputs.r[a + 6u]);
  vec3 v = vec3(inputs.r[a + 7u], inputs.r[a + 8u], inputs.r[a + 9u]);
  vec3 w = quat_rotate_fast(q, v);
  outputs.r[b + 2u] = w.x;
  outputs.r[b + 3u] = w.y;
  outputs.r[b + 4u] = w.z;
}
