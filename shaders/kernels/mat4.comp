#version 460
#extension GL_GOOGLE_include_directive : require
#define POINT_DIM 3
#include "points.glsl"

// v' = M (v, 1), the homogeneous transform of graphics code: M's columns are params[0..3].
point_t rotate_point(point_t v) { return mat4_transform_point(mat4(pc.params[0], pc.params[1], pc.params[2], pc.params[3]), v); }
