#version 460
#extension GL_GOOGLE_include_directive : require
#define POINT_DIM 3
#include "points.glsl"

// t = 2 u x v; v' = v + w t + u x t; q = params[0].
point_t rotate_point(point_t v) { return quat_rotate_fast(pc.params[0], v); }
