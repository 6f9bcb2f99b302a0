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
