#version 460
#extension GL_GOOGLE_include_directive : require
#define POINT_DIM 3
#include "points.glsl"

// q v q* as two Hamilton products; q = params[0].
point_t rotate_point(point_t v) { return quat_rotate_sandwich(pc.params[0], v); }
