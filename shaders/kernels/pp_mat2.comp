#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 2
#define IN1 4
#define OUT 2
#include "records.glsl"

// M_i v_i, M_i stored as 4 floats, column-major (16 bytes).
void process(uint i) {
  vec4 m = in1_vec4(i, 0u);
  out2(i, mat2(m.x, m.y, m.z, m.w) * in0_vec2(i, 0u));
}
