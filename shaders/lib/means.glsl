// The terms of the two means of many rotations (lecture, "Not Covered": Lie groups are "*very*
// useful for taking averages of rotations"). Each rotation contributes one term; a reduction
// (reduction.glsl) sums the terms on the device and the host turns the sum into the mean
// (src/means/means.cpp). Common GLSL/C++ subset: see rotation.glsl.

// The chordal L2 mean (Markley, Cheng, Crassidis and Oshman 2007, "Averaging Quaternions"; the
// method of scipy's Rotation.mean): the mean is the unit eigenvector of the largest eigenvalue of
// M = sum_i w_i q_i q_i^T, which minimises sum_i w_i |R(q) - R(q_i)|_F^2. The term is
// symmetric, and unchanged by q -> -q: a mix of signs needs no care. The reduction sums its ten
// distinct entries (columns 0-3 from the diagonal down). 4 mul for w q, 10 mul for the entries.
mat4 chordal_term(vec4 q, real w) { return outerProduct(w * q, q); }

// The Karcher (geodesic) mean's step at mu: the tangent vector log(mu^-1 q) of q seen from mu,
// weighted, beside the weight. mu <- mu exp(sum w_i v_i / sum w_i) until the step is below the
// tolerance. so3_log takes the shorter of q and -q (quat_canonical), so a mix of signs is the
// same rotation. mu^-1 = mu* for unit mu. 28 for the product, so3_log's 12 and atan2 on its
// general path, 3 mul for the weight.
vec4 karcher_term(vec4 mu, vec4 q, real w) {
  return vec4(w * so3_log(quat_multiply(quat_conjugate(mu), q)), w);
}
