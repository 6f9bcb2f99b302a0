#version 460
#extension GL_GOOGLE_include_directive : require
#define POINT_DIM 3
#include "points.glsl"

// R v; the columns of R are params[0..2].xyz.
point_t rotate_point(point_t v) { return mat3(quat_vector(pc.params[0]), quat_vector(pc.params[1]), quat_vector(pc.params[2])) * v; }
