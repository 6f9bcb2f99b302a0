#version 460
#extension GL_GOOGLE_include_directive : require
#define POINT_DIM 3
#include "points.glsl"

// Rodrigues' formula: axis k = params[0].xyz, cos t = params[0].w, sin t = params[1].x.
point_t rotate_point(point_t v) { return rodrigues_rotate(quat_vector(pc.params[0]), pc.params[0].w, pc.params[1].x, v); }
