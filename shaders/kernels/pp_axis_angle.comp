#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 3
#define IN1 4
#define OUT 3
#include "records.glsl"

// Rodrigues with k_i, t_i stored as (k, t) (16 bytes): cos and sin are evaluated per point.
void process(uint i) {
  vec4 aa = in1_vec4(i, 0u);
  out3(i, rodrigues_rotate(vec3(aa.x, aa.y, aa.z), cos(aa.w), sin(aa.w), in0_vec3(i, 0u)));
}
