// Conversions between rotation representations: quaternion <-> matrix (Shepperd), axis-angle <->
// quaternion, Euler angles <-> matrix and quaternion in all 12 axis orders.
// Common GLSL/C++ subset: see rotation.glsl. Needs rotation.glsl (quat_vector, quat_multiply).
//
// Euler angles, intrinsic order (a, b, c) with angles t = (t1, t2, t3):
//   R = R_a(t1) R_b(t2) R_c(t3)
// (lecture, "Euler Angles": R = Rx Ry Rz is the order (0, 1, 2)). Axes are 0 = x, 1 = y, 2 = z.
// The intrinsic order (a, b, c) is the extrinsic order (c, b, a) with the angles reversed; the
// host (src/math/euler.hpp) names both. Tait-Bryan orders have a != c, proper Euler orders a == c.

// q v q* written as a matrix (the expansion of the sandwich for unit q = (w, u); Shoemake 1985).
// 9 products, then 3 FLOPs per diagonal and 2 per off-diagonal entry: 30 FLOPs.
mat3 quat_to_mat3(vec4 q) {
  real x = q.x;
  real y = q.y;
  real z = q.z;
  real w = q.w;
  real xx = x * x, yy = y * y, zz = z * z;
  real xy = x * y, xz = x * z, yz = y * z;
  real wx = w * x, wy = w * y, wz = w * z;
  return mat3(vec3(real(1) - real(2) * (yy + zz), real(2) * (xy + wz), real(2) * (xz - wy)),
              vec3(real(2) * (xy - wz), real(1) - real(2) * (xx + zz), real(2) * (yz + wx)),
              vec3(real(2) * (xz + wy), real(2) * (yz - wx), real(1) - real(2) * (xx + yy)));
}

// Shepperd's method (J. Guidance and Control 1(3), 1978): of 4w^2 = 1 + tr R and
// 4x^2 = 1 + 2 R_00 - tr R (and y, z alike), take the square root of the largest, so the divisor
// is at least 1/2 and no cancellation reaches it; the other three components come from sums and
// differences of off-diagonal pairs. m[j][i] is R_ij (column-major). The sign of the result is
// that of its largest component (q and -q are the same rotation).
vec4 mat3_to_quat(mat3 m) {
  real m00 = m[0][0];
  real m11 = m[1][1];
  real m22 = m[2][2];
  real t = m00 + m11 + m22;
  if (t >= m00 && t >= m11 && t >= m22) {
    real r = sqrt(real(1) + t);
    real s = real(0.5) / r;
    return vec4((m[1][2] - m[2][1]) * s, (m[2][0] - m[0][2]) * s, (m[0][1] - m[1][0]) * s,
                real(0.5) * r);
  }
  if (m00 >= m11 && m00 >= m22) {
    real r = sqrt(real(1) + m00 - m11 - m22);
    real s = real(0.5) / r;
    return vec4(real(0.5) * r, (m[1][0] + m[0][1]) * s, (m[2][0] + m[0][2]) * s,
                (m[1][2] - m[2][1]) * s);
  }
  if (m11 >= m22) {
    real r = sqrt(real(1) - m00 + m11 - m22);
    real s = real(0.5) / r;
    return vec4((m[1][0] + m[0][1]) * s, real(0.5) * r, (m[2][1] + m[1][2]) * s,
                (m[2][0] - m[0][2]) * s);
  }
  real r = sqrt(real(1) - m00 - m11 + m22);
  real s = real(0.5) / r;
  return vec4((m[2][0] + m[0][2]) * s, (m[2][1] + m[1][2]) * s, real(0.5) * r,
              (m[0][1] - m[1][0]) * s);
}

// v rotated by the angle t about the unit axis k, aa = vec4(k, t): Rodrigues (rotation.glsl)
// with cos t and sin t evaluated here.
vec3 axis_angle_rotate(vec4 aa, vec3 v) {
  return rodrigues_rotate(vec3(aa.x, aa.y, aa.z), portable_cos(aa.w), portable_sin(aa.w), v);
}

// q = cos(t/2) + sin(t/2) k for the unit axis k and angle t: aa = vec4(k, t)
// (lecture, "Rotation from Axis/Angle, Revisited").
vec4 axis_angle_to_quat(vec4 aa) {
  real h = real(0.5) * aa.w;
  return vec4(vec3(aa.x, aa.y, aa.z) * portable_sin(h), portable_cos(h));
}

// The inverse: vec4(k, t) with t in [0, pi] (q or -q, whichever has w >= 0), t = 2 atan2(|u|, w)
// (accurate for every t, unlike 2 acos(w) near t = 0); k = (1, 0, 0) for the identity.
vec4 quat_to_axis_angle(vec4 q) {
  vec4 p = quat_canonical(q);
  vec3 u = quat_vector(p);
  real w = p.w;
  real n = length(u);
  if (n == real(0)) return vec4(real(1), real(0), real(0), real(0));
  return vec4(u / n, real(2) * portable_atan2(n, w));
}

// The rotation by t about coordinate axis `axis`, given c = cos t and s = sin t: the lecture's
// Rx, Ry, Rz with rows and columns (axis + 1, axis + 2) mod 3 holding [c -s; s c].
mat3 axis_rotation(int axis, real c, real s) {
  mat3 m = mat3(real(1));
  int i = (axis + 1) % 3;
  int j = (axis + 2) % 3;
  m[i][i] = c;
  m[j][j] = c;
  m[i][j] = s;
  m[j][i] = -s;
  return m;
}

// m R_axis(t), given c = cos t and s = sin t: right-multiplying by an axis rotation mixes only
// columns i and j of m, col_i' = c col_i + s col_j and col_j' = c col_j - s col_i. 12 mul + 6 add
// where a full mat3 product takes 27 + 18, with the same roundings: the product's other terms
// are exact zeros and ones.
mat3 times_axis_rotation(mat3 m, int axis, real c, real s) {
  int i = (axis + 1) % 3;
  int j = (axis + 2) % 3;
  vec3 mi = m[i];
  vec3 mj = m[j];
  m[i] = mi * c + mj * s;
  m[j] = mj * c - mi * s;
  return m;
}

// R = R_a(t1) R_b(t2) R_c(t3): 3 sin, 3 cos, R_a as it is and two column rotations (24 mul +
// 12 add).
mat3 euler_to_mat3(int a, int b, int c, vec3 t) {
  mat3 m = axis_rotation(a, portable_cos(t.x), portable_sin(t.x));
  m = times_axis_rotation(m, b, portable_cos(t.y), portable_sin(t.y));
  return times_axis_rotation(m, c, portable_cos(t.z), portable_sin(t.z));
}

// cos(t/2) + sin(t/2) e_axis.
vec4 axis_quat(int axis, real t) {
  vec4 q = vec4(real(0), real(0), real(0), portable_cos(real(0.5) * t));
  q[axis] = portable_sin(real(0.5) * t);
  return q;
}

// q = q_a(t1) q_b(t2) q_c(t3): 3 sin, 3 cos, two Hamilton products (56 FLOPs).
vec4 euler_to_quat(int a, int b, int c, vec3 t) {
  return quat_multiply(quat_multiply(axis_quat(a, t.x), axis_quat(b, t.y)), axis_quat(c, t.z));
}

// An angle in (-2 pi, 2 pi) moved into [-pi, pi].
real wrap_angle(real t) {
  real pi = real(3.14159265358979323846);
  if (t > pi) return t - real(2) * pi;
  if (t < -pi) return t + real(2) * pi;
  return t;
}

// Euler angles of the intrinsic order (a, b, c) from a unit quaternion, by the direct method of
// Bernardes and Viollet (PLoS ONE 17(11), 2022), the one scipy uses, for every order at once:
// the middle angle is 2 atan2(|(c, d)|, |(a, b)|) of a permuted quaternion, the outer ones are the
// sum and difference of two half-angles. Returns vec4(t1, t2, t3, lock): at gimbal lock (the
// middle angle within 2^-20 of 0 or pi, i.e. t2 = +-pi/2 for Tait-Bryan orders) only t1 + t3 or
// t1 - t3 is defined; then t3 = 0 as in scipy and lock = 1. The matrix of the result is correct
// in every case. Tait-Bryan t2 is in [-pi/2, pi/2], proper Euler t2 in [0, pi], t1, t3 in
// [-pi, pi].
vec4 quat_to_euler(vec4 q, int a, int b, int c) {
  // As an extrinsic sequence (i, j, k) = (c, b, a).
  int i = c;
  int j = b;
  int k = a;
  bool proper = i == k;
  if (proper) k = 3 - i - j;
  real sign = real((i - j) * (j - k) * (k - i) / 2);  // the Levi-Civita symbol e_ijk
  real qa, qb, qc, qd;
  if (proper) {
    qa = q.w;
    qb = q[i];
    qc = q[j];
    qd = q[k] * sign;
  } else {
    qa = q.w - q[j];
    qb = q[i] + q[k] * sign;
    qc = q[j] + q.w;
    qd = q[k] * sign - q[i];
  }
  real pi = real(3.14159265358979323846);
  real middle = real(2) * portable_atan2(length(vec2(qc, qd)), length(vec2(qa, qb)));
  real half_sum = portable_atan2(qb, qa);
  real half_diff = portable_atan2(qd, qc);
  real threshold = real(0.00000095367431640625);  // 2^-20
  real lock = real(0);
  real first = half_sum + half_diff;
  real third = half_sum - half_diff;
  if (abs(middle) <= threshold || abs(middle - pi) <= threshold) {
    lock = real(1);
    third = real(0);
    first = abs(middle) <= threshold ? real(2) * half_sum : real(2) * half_diff;
  }
  if (!proper) {
    first = first * sign;
    middle = middle - real(0.5) * pi;
  }
  return vec4(wrap_angle(first), middle, wrap_angle(third), lock);
}

// Extraction from a matrix goes through Shepperd's quaternion, which is stable for every
// rotation, so the angles inherit its accuracy.
vec4 mat3_to_euler(mat3 m, int a, int b, int c) { return quat_to_euler(mat3_to_quat(m), a, b, c); }
