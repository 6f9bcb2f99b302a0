#version 460
#extension GL_GOOGLE_include_directive : require
#include "plain.glsl"

// The copy: the plain shader's own bandwidth ceiling.
vec3 plain_transform(vec3 v) { return v; }
