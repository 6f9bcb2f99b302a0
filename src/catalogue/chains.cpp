// Composition chains: K compositions of one step in each representation, in float and in double,
// against the exact K-fold rotation, with the drift off the group each leaves.
#include <algorithm>
#include <array>

#include <glm/gtx/orthonormalize.hpp>

#include "accuracy/error_stats.hpp"
#include "catalogue/catalogue.hpp"
#include "catalogue/groups.hpp"
#include "catalogue/records.hpp"

namespace rotbench::catalogue {

RecordParams chain_params(int steps, int every) {
  RecordParams p{};
  p[0] = static_cast<float>(steps);
  p[1] = static_cast<float>(every);
  return p;
}

namespace {

constexpr std::string_view kGroup = "chain";

// --- inputs ------------------------------------------------------------------------------------

// Steps of random axis and angle in [-pi, pi] (about z for the complex chain); the truth is the
// step's axis and angle as the kernel reads them (computed in double from its rounded record, so
// an f32 chain is judged on its composition, not on the rounding of its step).
template <Storage S, typename Real>
Records chain_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  Random random(seed);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (S == Storage::complex) {
      const double t = random.uniform(-kPi, kPi);
      push<Real>(r.in0, {std::cos(t), std::sin(t)});
      const double* z = &r.in0[2 * i];
      r.truth.insert(r.truth.end(), {0, 0, 1, std::atan2(z[1], z[0])});
    } else {
      const glm::dquat q = uniform_rotation(random);
      glm::dquat stored;
      if constexpr (S == Storage::quat) {
        push<Real>(r.in0, {q.x, q.y, q.z, q.w});
        stored = glm::normalize(quat_at(&r.in0[4 * i]));
      } else {
        const glm::dmat3 m = glm::mat3_cast(q);
        push<Real>(r.in0, {m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1],
                           m[2][2]});
        stored = glm::quat_cast(glm::orthonormalize(mat3_at(&r.in0[9 * i])));
      }
      if (stored.w < 0) stored = -stored;
      const double s = glm::length(glm::dvec3(stored.x, stored.y, stored.z));
      const glm::dvec3 k =
          s > 0 ? glm::dvec3(stored.x, stored.y, stored.z) / s : glm::dvec3(1, 0, 0);
      r.truth.insert(r.truth.end(), {k.x, k.y, k.z, 2 * std::atan2(s, stored.w)});
    }
  }
  return r;
}

// --- oracles -----------------------------------------------------------------------------------

// The angle between the composed rotation and the exact K-fold power, the rotation by K t about
// k, evaluated in long double; reported per step, in eps (2^-23 rad).
template <Storage S>
double chain_error(const RecordParams& params, const double*, const double*, const double* truth,
                   const double* out) {
  const long double steps = params[0];
  const long double half = steps * static_cast<long double>(truth[3]) / 2;
  const auto c = static_cast<double>(std::cos(half));
  const auto s = static_cast<double>(std::sin(half));
  const glm::dquat exact(c, s * truth[0], s * truth[1], s * truth[2]);
  glm::dquat got;
  if constexpr (S == Storage::quat) {
    got = quat_at(out);
  } else if constexpr (S == Storage::mat3) {
    got = glm::quat_cast(glm::orthonormalize(mat3_at(out)));
  } else {
    const double t = std::atan2(out[1], out[0]);
    got = glm::dquat(std::cos(t / 2), 0, 0, std::sin(t / 2));
  }
  return rotation_distance(got, exact) / (kEps * static_cast<double>(std::max(1.0L, steps)));
}

template <Storage S>
Drift chain_drift(const double* out) {
  Drift d;
  if constexpr (S == Storage::quat) {
    d.scale = std::abs(glm::length(glm::dvec4(out[0], out[1], out[2], out[3])) - 1);
  } else if constexpr (S == Storage::complex) {
    d.scale = std::abs(std::hypot(out[0], out[1]) - 1);
  } else {
    const glm::dmat3 m = mat3_at(out);
    for (int c = 0; c < 3; ++c) d.scale = std::max(d.scale, std::abs(glm::length(m[c]) - 1));
    const glm::dmat3 e = glm::transpose(m) * m - glm::dmat3(1);
    double sum = 0;
    for (int c = 0; c < 3; ++c) sum += glm::dot(e[c], e[c]);
    d.orthogonality = std::sqrt(sum);
    d.det = std::abs(glm::determinant(m) - 1);
  }
  return d;
}

// --- references: the chain loop of shaders/kernels/*_chain.comp, in T --------------------------

template <Storage S, typename T>
void chain_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  using L = math::Glsl<T>;
  L lib{};
  const auto steps = static_cast<unsigned>(p[0]);
  const auto every = static_cast<unsigned>(p[1]);
  auto run = [&](auto r, const auto& s, auto multiply, auto renormalize) {
    for (unsigned k = 1; k <= steps; ++k) {
      r = multiply(r, s);
      if (every != 0 && k % every == 0) r = renormalize(r);
    }
    Io<T>::put(out, r);
  };
  if constexpr (S == Storage::quat) {
    run(
        typename L::vec4(0, 0, 0, 1), Io<T>::v4(in0),
        [&](auto a, auto b) { return lib.quat_multiply(a, b); },
        [&](auto q) { return lib.quat_renormalize(q); });
  } else if constexpr (S == Storage::mat3) {
    run(
        typename L::mat3(T(1)), Io<T>::m3(in0), [](auto a, auto b) { return a * b; },
        [&](auto m) { return lib.mat3_renormalize(m); });
  } else {
    run(
        typename L::vec2(1, 0), Io<T>::v2(in0),
        [&](auto a, auto b) { return lib.complex_multiply(a, b); },
        [&](auto z) { return lib.complex_renormalize(z); });
  }
}

const RecordParams kChain = chain_params(1000, 0);

// The f64 chains are the same shaders with REAL_DOUBLE (shaders/lib/records.glsl).
// A per-step bound adds every step's largest error with one sign; the drift of K independent
// roundings grows like sqrt K instead (a random walk), so per step like 1/sqrt K of the bound.
#define ROTBENCH_CHAIN_GAP                                                                     \
  "the bound adds each of the K steps' largest error with one sign, linearly; the steps' "     \
  "roundings are near independent, so their drift grows like sqrt K, a random walk, and per "  \
  "step like 1/sqrt K of the bound: 1/31.6 at the default K = 1000; a rounding's RMS, u/sqrt " \
  "3, is below its largest u besides"
const std::array kKernels{
    RecordKernel{
        .name = "quat_chain",
        .group = kGroup,
        .formula = "q <- q s, K times",
        .glsl = "quat_multiply",
        .shader = "quat_chain.comp",
        .in0 = 4,
        .out = 4,
        .truth_size = 4,
        .flops = 28,
        .error_bound = 8.0,
        .error_unit = kPerStep,
        .error_bound_why =
            "each Hamilton product adds <= 4u relative to |q|; the angle error grows at most "
            "linearly (<= ~8u per step; random rounding makes it grow "
            "like sqrt K)",
        .error_bound_gap = ROTBENCH_CHAIN_GAP,
        .default_params = kChain,
        .inputs = chain_inputs<Storage::quat, float>,
        .reference = chain_ref<Storage::quat, float>,
        .error = chain_error<Storage::quat>,
        .drift = chain_drift<Storage::quat>},
    RecordKernel{.name = "mat3_chain",
                 .group = kGroup,
                 .formula = "R <- R S, K times",
                 .glsl = "mat3 * mat3",
                 .shader = "mat3_chain.comp",
                 .in0 = 9,
                 .out = 9,
                 .truth_size = 4,
                 .flops = 45,
                 .error_bound = 8.0,
                 .error_unit = kPerStep,
                 .error_bound_why = "each product adds <= gamma_3 ~ 3u per entry of an orthonormal "
                                    "matrix: <= ~6u per step",
                 .error_bound_gap = ROTBENCH_CHAIN_GAP,
                 .default_params = kChain,
                 .inputs = chain_inputs<Storage::mat3, float>,
                 .reference = chain_ref<Storage::mat3, float>,
                 .error = chain_error<Storage::mat3>,
                 .drift = chain_drift<Storage::mat3>},
    RecordKernel{.name = "complex_chain",
                 .group = kGroup,
                 .formula = "z <- z s, K times",
                 .glsl = "complex_multiply",
                 .shader = "complex_chain.comp",
                 .in0 = 2,
                 .out = 2,
                 .truth_size = 4,
                 .flops = 6,
                 .error_bound = 4.0,
                 .error_unit = kPerStep,
                 .error_bound_why = "each complex product adds <= 2u relative: <= ~3u per step",
                 .error_bound_gap = ROTBENCH_CHAIN_GAP,
                 .default_params = kChain,
                 .inputs = chain_inputs<Storage::complex, float>,
                 .reference = chain_ref<Storage::complex, float>,
                 .error = chain_error<Storage::complex>,
                 .drift = chain_drift<Storage::complex>},
    RecordKernel{.name = "quat_chain_f64",
                 .group = kGroup,
                 .formula = "q <- q s, K times, in double",
                 .glsl = "quat_multiply",
                 .shader = "quat_chain.comp",
                 .defines = "REAL_DOUBLE",
                 .precision = Precision::f64,
                 .in0 = 4,
                 .out = 4,
                 .truth_size = 4,
                 .flops = 28,
                 .error_bound = 1e-7,
                 .error_unit = kPerStep,
                 .error_bound_why = "as quat_chain with u = 2^-53 (2^-29 of the float u)",
                 .error_bound_gap = ROTBENCH_CHAIN_GAP,
                 .default_params = kChain,
                 .inputs = chain_inputs<Storage::quat, double>,
                 .reference = chain_ref<Storage::quat, double>,
                 .error = chain_error<Storage::quat>,
                 .drift = chain_drift<Storage::quat>},
    RecordKernel{.name = "mat3_chain_f64",
                 .group = kGroup,
                 .formula = "R <- R S, K times, in double",
                 .glsl = "mat3 * mat3",
                 .shader = "mat3_chain.comp",
                 .defines = "REAL_DOUBLE",
                 .precision = Precision::f64,
                 .in0 = 9,
                 .out = 9,
                 .truth_size = 4,
                 .flops = 45,
                 .error_bound = 1e-7,
                 .error_unit = kPerStep,
                 .error_bound_why = "as mat3_chain with u = 2^-53",
                 .error_bound_gap = ROTBENCH_CHAIN_GAP,
                 .default_params = kChain,
                 .inputs = chain_inputs<Storage::mat3, double>,
                 .reference = chain_ref<Storage::mat3, double>,
                 .error = chain_error<Storage::mat3>,
                 .drift = chain_drift<Storage::mat3>},
    RecordKernel{.name = "complex_chain_f64",
                 .group = kGroup,
                 .formula = "z <- z s, K times, in double",
                 .glsl = "complex_multiply",
                 .shader = "complex_chain.comp",
                 .defines = "REAL_DOUBLE",
                 .precision = Precision::f64,
                 .in0 = 2,
                 .out = 2,
                 .truth_size = 4,
                 .flops = 6,
                 .error_bound = 1e-7,
                 .error_unit = kPerStep,
                 .error_bound_why = "as complex_chain with u = 2^-53",
                 .error_bound_gap = ROTBENCH_CHAIN_GAP,
                 .default_params = kChain,
                 .inputs = chain_inputs<Storage::complex, double>,
                 .reference = chain_ref<Storage::complex, double>,
                 .error = chain_error<Storage::complex>,
                 .drift = chain_drift<Storage::complex>},
};

}  // namespace

std::span<const RecordKernel> chain_kernels() { return kKernels; }

}  // namespace rotbench::catalogue
