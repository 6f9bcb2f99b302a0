#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 3
#define IN1 4
#define OUT 3
#include "records.glsl"

// v' = q_i v_i q_i*, by quat_rotate_fast; q_i stored as (x, y, z, w) (16 bytes).
void process(uint i) { out3(i, quat_rotate_fast(in1_vec4(i, 0u), in0_vec3(i, 0u))); }
