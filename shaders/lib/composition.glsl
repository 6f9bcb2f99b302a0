// Renormalisation of composed rotations: a product of rotations rounded to float drifts off the
// rotation group, and these map it back. Common GLSL/C++ subset: see rotation.glsl.

// A quaternion scaled back to unit length.
vec4 quat_renormalize(vec4 q) { return q / length(q); }

// Gram-Schmidt on the columns (x, then y against x, then z = x cross y): the nearest rotation in
// the first-order sense, and det = +1 by construction.
mat3 mat3_renormalize(mat3 m) {
  vec3 x = normalize(m[0]);
  vec3 y = normalize(m[1] - x * dot(x, m[1]));
  return mat3(x, y, cross(x, y));
}

// z scaled by 2 / (1 + |z|^2): for |z|^2 = 1 + d this leaves |z|^2 = 1 - d^2 / 4 + O(d^3), no
// square root and no division by |z| (the first-order renormalisation Sophus uses).
vec2 complex_renormalize(vec2 z) { return z * (real(2) / (real(1) + dot(z, z))); }
