#version 460
#extension GL_GOOGLE_include_directive : require
#define POINT_DIM 2
#include "points.glsl"

// z v for the unit complex z = params[0].xy = (cos t, sin t).
point_t rotate_point(point_t v) { return complex_multiply(vec2(pc.params[0].x, pc.params[0].y), v); }
