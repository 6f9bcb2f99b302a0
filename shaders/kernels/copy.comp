#version 460
#extension GL_GOOGLE_include_directive : require
#include "points.glsl"

// Moves a rotation's bytes without arithmetic: the bandwidth ceiling. POINT_DIM comes from the build (copy, copy2).
point_t rotate_point(point_t v) { return v; }
