// rotbench rotation library: the one definition of every rotation formula in rotbench.
//
// Written in the common subset of GLSL 4.60 and C++/GLM, so the same text is compiled into the
// compute kernels (by glslangValidator) and into the float CPU references (src/math/glsl.hpp,
// which includes this file inside a template). The GPU result and its CPU reference are
// therefore the same formula, and the float64 oracle (GLM's mat3_cast in double) is the
// independent check of both. Subset rules: the scalar type is `real`, literals are written
// `real(2)`, components are read as .x .y .z .w (no multi-component swizzles), no in/out
// parameters.
//
// Conventions (README "Conventions"):
// - Active rotations of column vectors: v' = R v. Matrices are column-major (GLSL and GLM).
// - A quaternion is stored as vec4(x, y, z, w): w is the scalar part and (x, y, z) the vector
//   part u, so q = cos(t/2) + sin(t/2) u rotates by angle t about the unit axis u (lecture,
//   "Rotation from Axis/Angle, Revisited"). This is glm::quat's memory order.
// - A unit complex number is vec2(re, im) = (cos t, sin t); 2D points are vec2(x, y) = x + iy.
// - Angles are in radians.

// PRECISE marks the results whose rounding must be the formula's as written: GLSL `precise`
// (SPIR-V NoContraction, which Mesa's NIR turns into exact operations: no a * b + c fused into
// an FMA, no reassociation) in kernels built with ROTBENCH_PRECISE (the *_precise variants);
// empty otherwise, and in C++, where -ffp-contract=off already holds. Without it lavapipe
// evaluates quat_rotate_fast's v + w t + u x t as ((v + w t) + u_y t_z) - u_z t_y
// (docs/performance.md).
#ifndef PRECISE
#define PRECISE
#endif

// The vector part u of q = (w, u).
vec3 quat_vector(vec4 q) { return vec3(q.x, q.y, q.z); }

// q* = (w, -u): the inverse of a unit quaternion.
vec4 quat_conjugate(vec4 q) { return vec4(-quat_vector(q), q.w); }

// Of q and -q (the same rotation), the one with w >= 0: the rotation by an angle in [0, pi].
vec4 quat_canonical(vec4 q) { return q.w < real(0) ? -q : q; }

// Hamilton product in scalar + vector form (lecture, "Quaternions—Scalar + Vector Form"):
//   (a, u)(b, v) = (ab - u.v, a v + b u + u x v).
// 16 mul + 12 add.
vec4 quat_multiply(vec4 p, vec4 q) {
  vec3 u = quat_vector(p);
  vec3 v = quat_vector(q);
  PRECISE vec4 r = vec4(p.w * v + q.w * u + cross(u, v), p.w * q.w - dot(u, v));
  return r;
}

// The lecture's sandwich q x q*, with x = (0, v) a pure imaginary quaternion: two full Hamilton
// products as written, 56 FLOPs. The result is pure imaginary for unit q.
vec3 quat_rotate_sandwich(vec4 q, vec3 v) {
  return quat_vector(quat_multiply(quat_multiply(q, vec4(v, real(0))), quat_conjugate(q)));
}

// The sandwich expanded for unit q = (w, u) (the form in glm/detail/type_quat.inl):
//   t = 2 u x v;  v' = v + w t + u x t.
// 30 FLOPs: two cross products (9 each), 3 + 3 scalings, 6 adds.
vec3 quat_rotate_fast(vec4 q, vec3 v) {
  vec3 u = quat_vector(q);
  PRECISE vec3 t = real(2) * cross(u, v);
  PRECISE vec3 r = v + q.w * t + cross(u, t);
  return r;
}

// Rodrigues' rotation about the unit axis k by angle t, given c = cos t and s = sin t:
//   v' = v c + (k x v) s + k (k.v)(1 - c).
// 31 FLOPs: 3 + 9 + 3 + 5 + 1 + 1 + 3 + 6.
vec3 rodrigues_rotate(vec3 k, real c, real s, vec3 v) {
  return v * c + cross(k, v) * s + k * (dot(k, v) * (real(1) - c));
}

// The homogeneous transform graphics code applies to a point: v' = M (v, 1) for the 4x4 matrix
// M = [R t; 0 1] of a rotation R and a translation t (column-major; its bottom row is not read).
// 21 FLOPs as written: the three rows' 4-term dot products with (x, y, z, 1).
vec3 mat4_transform_point(mat4 m, vec3 v) {
  vec4 r = m * vec4(v, real(1));
  return vec3(r.x, r.y, r.z);
}

// Complex product in rectangular form (lecture, "Complex Product—Rectangular Form"):
//   (a + bi)(c + di) = (ac - bd) + (ad + bc)i.
// 4 mul + 2 add; with a unit z = e^{it} it rotates w by t.
vec2 complex_multiply(vec2 z, vec2 w) {
  PRECISE vec2 r = vec2(z.x * w.x - z.y * w.y, z.x * w.y + z.y * w.x);
  return r;
}
