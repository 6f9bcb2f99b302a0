#version 460
#extension GL_GOOGLE_include_directive : require
#define POINT_DIM 2
#include "points.glsl"

// M v with M = [c -s; s c], column-major in params[0].
point_t rotate_point(point_t v) { return mat2(pc.params[0].x, pc.params[0].y, pc.params[0].z, pc.params[0].w) * v; }
