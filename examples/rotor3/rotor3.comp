#version 460
#extension GL_GOOGLE_include_directive : require
// The rotor of geometric algebra, a point kernel declared outside rotbench's tables
// (rotor3.toml): v' = R v R~, the sandwich of a vector between the rotor R = a + B, an even
// multivector of Cl(3,0) with B = b12 e12 + b23 e23 + b31 e31, and its reverse R~ = a - B.
// The kernel receives rotbench's quaternion encoding, q = (x, y, z, w) = w + xi + yj + zk; with
// i = -e23, j = -e31, k = -e12 the same rotation is R = w - x e23 - y e31 - z e12.
#define POINT_DIM 3
#include "points.glsl"

// S = R v, a vector and a trivector: each part a 3-term sum (e12 e1 = -e2, e12 e2 = e1,
// e23 e2 = -e3, e23 e3 = e2, e31 e3 = -e1, e31 e1 = e3; e12 e3 = e23 e1 = e31 e2 = e123).
// Then v' = <S R~>_1, each coordinate a 4-term sum (e123 e12 = -e3, e123 e23 = -e1,
// e123 e31 = -e2). 20 + 21 = 41 FLOPs; the signs of B are exact.
vec3 rotor_rotate(float a, vec3 b, vec3 v) {
  // b = (b23, b31, b12)
  float s1 = a * v.x + b.z * v.y - b.y * v.z;
  float s2 = a * v.y - b.z * v.x + b.x * v.z;
  float s3 = a * v.z - b.x * v.y + b.y * v.x;
  float s123 = b.z * v.z + b.x * v.x + b.y * v.y;
  return vec3(a * s1 + b.z * s2 + b.x * s123 - b.y * s3,
              a * s2 - b.z * s1 + b.x * s3 + b.y * s123,
              a * s3 + b.z * s123 - b.x * s2 + b.y * s1);
}

point_t rotate_point(point_t v) {
  vec4 q = pc.params[0];
  return rotor_rotate(q.w, -q.xyz, v);
}
