#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 3
#define IN1 0
#define OUT 1
#include "records.glsl"

// The point (x, y, z) of the slice k = params[5] is q0 = x + y i + z j + k k, as vec4(i, j, k, w);
// c = (params[1], params[2], params[3]) + params[4] as vec4(i, j, k, w); params[0] is the
// iteration limit.
void process(uint i) {
  vec3 p = in0_vec3(i, 0u);
  vec4 q0 = vec4(p.y, p.z, real(pc.params[5]), p.x);
  vec4 c = vec4(real(pc.params[1]), real(pc.params[2]), real(pc.params[3]), real(pc.params[4]));
  out1(i, 0u, quat_escape_iterations(q0, c, real(pc.params[0])));
}
