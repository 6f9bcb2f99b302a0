#version 460
#extension GL_GOOGLE_include_directive : require
#include "plain.glsl"

// quat_fast's formula, t = 2 u x v; v' = v + w t + u x t (rotation.glsl).
vec3 plain_transform(vec3 v) { return quat_rotate_fast(pc.q, v); }
