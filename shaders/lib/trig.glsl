// Portable sin, cos and atan2: the same rounding bound on every conformant Vulkan driver.
//
// GLSL's built-ins promise little: the Vulkan specification (appendix "Precision and Operation
// of SPIR-V Instructions") allows sin and cos an absolute error of 2^-11 and atan 4096 ulp, and
// drivers differ by that much (SwiftShader's sin errs by ~2^-12, lavapipe's atan by 29 ulp).
// These functions use only what the appendix bounds tightly: +, -, * correctly rounded, floor
// exact, division within 2.5 ulp; contraction into FMA (allowed without `precise`) removes a
// rounding and keeps every bound below. In float, in the common GLSL/C++ subset (rotation.glsl);
// src/math/glsl.hpp routes the double references to the C library instead. Bounds are derived in
// docs/trig.md, with u = 2^-24, and checked over every float of the domain by
// `rotbench_trig_search`.
//
// Coefficients: minimax over the reduced range for relative error, rounded to float
// (scripts/minimax.py prints them).

// sin r for |r| <= pi/4: r + r^3 S(r^2), S of degree 3 (approximation error <= 0.06u relative).
real sin_reduced(real r) {
  real s = r * r;
  real p = real(-0.00019839557) + s * real(2.7193055e-06);
  p = real(-0.16666667) + s * (real(0.008333331) + s * p);
  return r + r * s * p;
}

// cos r for |r| <= pi/4: 1 - r^2/2 + r^4 C(r^2), C of degree 2 (approximation error <= 0.02u).
real cos_reduced(real r) {
  real s = r * r;
  return real(1) - real(0.5) * s +
         s * s * (real(0.041666668) + s * (real(-0.0013888099) + s * real(2.4505493e-05)));
}

// r = x - k pi/2 with k = round(x 2/pi), by Cody and Waite's three-part pi/2: its first two parts
// have 12 significant bits, so k C1 and k C2 are exact for |k| < 2^12 (|x| < 6433), x - k C1 is
// exact (Sterbenz), and r errs by <= 1 ulp of r plus |k| 2^-58.
real half_pi_remainder(real x, real k) {
  return ((x - k * real(1.57080078125)) - k * real(-4.4535845518112183e-06)) -
         k * real(-8.705516e-10);
}

// k = round(x 2/pi): a k one off at a half-way point leaves |r| <= pi/4 (1 + 2^-20).
real half_pi_quadrant(real x) { return floor(x * real(0.63661975) + real(0.5)); }

// sin x = (sin r, cos r, -sin r, -cos r) for k mod 4 = 0..3. |error| <= 2.5u for |x| < 6433.
real portable_sin(real x) {
  real k = half_pi_quadrant(x);
  real r = half_pi_remainder(x, k);
  int q = int(k) & 3;
  real v = (q & 1) == 0 ? sin_reduced(r) : cos_reduced(r);
  return (q & 2) == 0 ? v : -v;
}

// cos x = (cos r, -sin r, -cos r, sin r) for k mod 4 = 0..3. |error| <= 2.5u for |x| < 6433.
real portable_cos(real x) {
  real k = half_pi_quadrant(x);
  real r = half_pi_remainder(x, k);
  int q = int(k) & 3;
  real v = (q & 1) == 0 ? cos_reduced(r) : sin_reduced(r);
  return ((q + 1) & 2) == 0 ? v : -v;
}

// atan a for 0 <= a <= 1: a + a^3 A(a^2), A of degree 8 (approximation error <= 0.33u relative).
real atan_unit(real a) {
  real s = a * a;
  real p = real(0.012619788) + s * real(-0.0021547321);
  p = real(-0.03451806) + s * p;
  p = real(0.061459873) + s * p;
  p = real(-0.08614745) + s * p;
  p = real(0.11025361) + s * p;
  p = real(-0.1427787) + s * p;
  p = real(0.19999713) + s * p;
  p = real(-0.3333333) + s * p;
  return a + a * s * p;
}

// lo / hi for 0 <= lo <= hi, 0 < hi, within 1 ulp whatever the driver's 2.5-ulp division: one
// Newton step on the quotient, q1 = q0 + (lo - q0 hi) / hi, where lo - q0 hi is exact but for
// the rounding of q0 hi (Sterbenz), and its quotient's own error is 2.5 ulp of a term 5u small.
real unit_quotient(real lo, real hi) {
  real q = lo / hi;
  return q + (lo - q * hi) / hi;
}

// atan2(y, x) in [-pi, pi], as GLSL's atan(y, x) and C's atan2 with signed zeros; +-0 for
// (+-0, 0). With a = min/max(|x|, |y|) in [0, 1]: atan a, then pi/2 - . when |y| > |x| and
// pi - . when x < 0, each constant as a float pair (hi + lo). Inputs scaled by 2^+-64 first,
// which is exact, keep the quotient clear of the division's range limits (2^-126, 2^126).
// |error| <= 4.5u + 1 ulp of the result.
//
// ROTBENCH_BUILTIN_ATAN (the catalogue's *_builtin kernels) puts the driver's own atan(y, x) in
// its place, which the precision rules allow 4096 ulp: so that each driver's atan error is
// measured beside this one's.
#ifdef ROTBENCH_BUILTIN_ATAN
real portable_atan2(real y, real x) { return atan(y, x); }
#else
real portable_atan2(real y, real x) {
  real ax = abs(x);
  real ay = abs(y);
  real hi = max(ax, ay);
  real lo = min(ax, ay);
  real scale = hi < real(5.421010862427522e-20)
                   ? real(1.8446744073709552e+19)
                   : (hi > real(1.8446744073709552e+19) ? real(5.421010862427522e-20) : real(1));
  real r = hi > real(0) ? atan_unit(unit_quotient(lo * scale, hi * scale)) : real(0);
  if (ay > ax) r = (real(1.5707964) - r) + real(-4.371139e-08);
  if (x < real(0)) r = (real(3.1415927) - r) + real(-8.742278e-08);
  return floatBitsToInt(y) < 0 ? -r : r;  // y's sign bit: atan2(-0, -1) = -pi
}
#endif
