// The exponential and logarithm maps of SO(3) and SO(2). The lecture ("Not Covered: Lie
// algebras/Lie Groups"): the exponential map takes axis/angle to a rotation, the logarithmic map
// back. The stable forms follow Sophus (so3.hpp, so2.hpp). Common GLSL/C++ subset: see
// rotation.glsl.
//
// A rotation vector w = t k (angle t, unit axis k) maps to q = exp(w/2) = (sin(t/2) k, cos(t/2)).

// Below |w| = 2^-7 the quotients are replaced by their Taylor series, whose next terms
// (t^6/46080 and t^6/645120) are below 2^-57: no cancellation, and w = 0 is no special case.
vec4 so3_exp(vec3 w) {
  real tt = dot(w, w);
  real t = sqrt(tt);
  real re;
  real im;  // sin(t/2) / t
  if (t < real(0.0078125)) {
    re = real(1) - tt * (real(1) / real(8) - tt / real(384));
    im = real(0.5) - tt * (real(1) / real(48) - tt / real(3840));
  } else {
    re = portable_cos(real(0.5) * t);
    im = portable_sin(real(0.5) * t) / t;
  }
  return vec4(w * im, re);
}

// log q = t k with t = 2 atan2(|u|, w) in [0, pi]: q is replaced by -q when w < 0 (the same
// rotation, the shorter vector). atan2 keeps full accuracy near t = pi (w -> 0), where 2 acos(w)
// or asin(|u|) lose half the digits. For |u| < 2^-7 w, 2 atan(x)/|u| with x = |u|/w is its series
// (2/w)(1 - x^2/3 + x^4/5), next term below 2^-45.
vec3 so3_log(vec4 q) {
  vec4 p = quat_canonical(q);
  vec3 u = quat_vector(p);
  real w = p.w;
  real n = length(u);
  real f;  // t / |u|
  if (n < real(0.0078125) * w) {
    real xx = (n / w) * (n / w);
    f = (real(2) / w) * (real(1) - xx * (real(1) / real(3) - xx / real(5)));
  } else {
    f = real(2) * portable_atan2(n, w) / n;
  }
  return u * f;
}

// SO(2): exp(i t) = cos t + i sin t; log z = atan2(im, re), in [-pi, pi].
vec2 so2_exp(real t) { return vec2(portable_cos(t), portable_sin(t)); }
real so2_log(vec2 z) { return portable_atan2(z.y, z.x); }
