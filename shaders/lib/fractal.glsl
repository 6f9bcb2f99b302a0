// Complex iteration (lecture, "Useless-But-Beautiful Example: Fractals"). Common GLSL/C++ subset: see
// rotation.glsl (complex_multiply).

// Iterations of z <- z^2 + c from z0 before |z| > 2 (the escape radius: past it the orbit
// diverges), at most max_iterations. Mandelbrot: z0 = 0 and c the pixel; Julia: z0 the pixel and
// c fixed. 2 mul for |z|^2, 1 add and the compare; z^2 + c as complex_multiply(z, z) + c:
// 4 mul, 4 add. 11 FLOPs per iteration.
real escape_iterations(vec2 z0, vec2 c, real max_iterations) {
  vec2 z = z0;
  real n = real(0);
  while (n < max_iterations && dot(z, z) <= real(4)) {
    z = complex_multiply(z, z) + c;
    n = n + real(1);
  }
  return n;
}

// Quaternion iteration (Norton 1982; Hart, Sandin and Kauffman, "Ray tracing deterministic 3-D
// fractals", 1989): the same z <- z^2 + c over quaternions, a 4D set whose 3D slices are
// rendered. q^2 for q = (w, u) is the Hamilton product q q with u x u = 0: (w^2 - u.u, 2 w u),
// 11 FLOPs; + c, 4 add; |q|^2, 4 mul and 3 add, and the compare. 23 FLOPs per iteration.
vec4 quat_square(vec4 q) {
  vec3 u = quat_vector(q);
  return vec4(real(2) * q.w * u, q.w * q.w - dot(u, u));
}

real quat_escape_iterations(vec4 q0, vec4 c, real max_iterations) {
  vec4 q = q0;
  real n = real(0);
  while (n < max_iterations && dot(q, q) <= real(4)) {
    q = quat_square(q) + c;
    n = n + real(1);
  }
  return n;
}
