// Interpolation between rotations (lecture, "Slerp"). Common GLSL/C++ subset: see rotation.glsl.

// The angle between unit 4-vectors p and q, 2 atan2(|p - q|, |p + q|): accurate to a few ulps at
// every angle (Kahan), where acos(p.q) loses half the digits near 0 and pi.
real quat_angle_between(vec4 p, vec4 q) {
  return real(2) * portable_atan2(length(p - q), length(p + q));
}

// The representative of q1 on q0's side of the sphere: q and -q are the same rotation, and the
// shorter arc is the one with q0.q1 >= 0.
vec4 quat_nearest(vec4 q0, vec4 q1) { return dot(q0, q1) < real(0) ? -q1 : q1; }

// SLERP (Shoemake 1985): Slerp(q0, q1, t) = q0 (q0^-1 q1)^t, evaluated as
//   (sin((1 - t) p) q0 + sin(t p) q1) / sin p,  p the angle between q0 and q1,
// on the shorter arc. Below p = 2^-10 the weights are 1 - t and t to within p^2/6 < 2^-21
// relative, and NLERP is used instead (sin p -> 0 would divide by zero at q0 = q1).
vec4 quat_slerp(vec4 q0, vec4 q1, real t) {
  vec4 q = quat_nearest(q0, q1);
  real p = quat_angle_between(q0, q);
  if (p < real(0.0009765625)) return normalize(q0 * (real(1) - t) + q * t);
  return (q0 * portable_sin((real(1) - t) * p) + q * portable_sin(t * p)) / portable_sin(p);
}

// NLERP: the chord between q0 and q1 (shorter arc), projected back onto the sphere. The path is
// the SLERP path, traversed at a speed that is not uniform in t.
vec4 quat_nlerp(vec4 q0, vec4 q1, real t) {
  return normalize(q0 * (real(1) - t) + quat_nearest(q0, q1) * t);
}

// The two interpolations the lecture warns about, for comparison with SLERP. Both return the
// rotation as a quaternion.

// Euler-angle lerp (order XYZ, R = Rx Ry Rz): "strange-looking paths, non-uniform rotation
// speed" (lecture, "Interpolating Rotations"). Needs conversions.glsl.
vec4 euler_lerp(vec3 e0, vec3 e1, real t) { return euler_to_quat(0, 1, 2, e0 * (real(1) - t) + e1 * t); }

// Matrix lerp, re-orthonormalised by Gram-Schmidt (composition.glsl) and converted by Shepperd:
// the entrywise average of two rotations is not one.
vec4 mat3_lerp(mat3 r0, mat3 r1, real t) {
  return mat3_to_quat(mat3_renormalize(r0 * (real(1) - t) + r1 * t));
}
