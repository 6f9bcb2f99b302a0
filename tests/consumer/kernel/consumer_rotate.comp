#version 460
#extension GL_GOOGLE_include_directive : require
// A consumer's own point kernel over the installed library: the frame (points.glsl) and its
// quat_rotate_fast, declared in consumer_rotate.toml and held to its bound by ctest.
#define POINT_DIM 3
#include "points.glsl"

point_t rotate_point(point_t v) { return quat_rotate_fast(pc.params[0], v); }
