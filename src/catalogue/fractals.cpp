// Complex iteration: the Mandelbrot and Julia sets, z <- z^2 + c, their escape counts against the
// same iteration in double.
#include <algorithm>
#include <array>
#include <complex>

#include "catalogue/catalogue.hpp"
#include "catalogue/groups.hpp"
#include "catalogue/records.hpp"

namespace rotbench::catalogue {

RecordParams fractal_params(int iterations, glm::dvec2 julia_c) {
  RecordParams p{};
  p[0] = static_cast<float>(iterations);
  p[1] = static_cast<float>(julia_c.x);
  p[2] = static_cast<float>(julia_c.y);
  return p;
}

RecordParams quat_julia_params(int iterations, const glm::dquat& c, double slice_k) {
  RecordParams p{};
  p[0] = static_cast<float>(iterations);
  p[1] = static_cast<float>(c.x);
  p[2] = static_cast<float>(c.y);
  p[3] = static_cast<float>(c.z);
  p[4] = static_cast<float>(c.w);
  p[5] = static_cast<float>(slice_k);
  return p;
}

Records volume_inputs(std::size_t width, std::size_t height, std::size_t depth,
                      const glm::dvec4& view, double z_front) {
  Records r;
  const Records pixels = pixel_inputs(width, height, view);
  r.count = pixels.count * depth;
  r.in0.reserve(3 * r.count);
  for (std::size_t p = 0; p < pixels.count; ++p) {
    for (std::size_t d = 0; d < depth; ++d) {
      const double z =
          z_front * (1 - 2 * (static_cast<double>(d) + 0.5) / static_cast<double>(depth));
      push(r.in0, {pixels.in0[2 * p], pixels.in0[2 * p + 1], z});
    }
  }
  return r;
}

Records pixel_inputs(std::size_t width, std::size_t height, const glm::dvec4& view) {
  Records r;
  r.count = width * height;
  for (std::size_t y = 0; y < height; ++y) {
    for (std::size_t x = 0; x < width; ++x) {
      const double fx = (static_cast<double>(x) + 0.5) / static_cast<double>(width);
      const double fy = (static_cast<double>(y) + 0.5) / static_cast<double>(height);
      push(r.in0, {view.x + fx * (view.z - view.x), view.w - fy * (view.w - view.y)});
    }
  }
  return r;
}

namespace {

constexpr std::string_view kGroup = "fractal";

// --- inputs ------------------------------------------------------------------------------------

// An image of n pixels with the view's aspect ratio, padded with the view's corner point.
Records view_inputs(std::size_t n, const glm::dvec4& view) {
  const double aspect = (view.z - view.x) / (view.w - view.y);
  const auto width = static_cast<std::size_t>(
      std::max(1.0, std::floor(std::sqrt(static_cast<double>(n) * aspect))));
  const std::size_t height = std::max<std::size_t>(1, n / width);
  Records r = pixel_inputs(width, height, view);
  r.count = n;
  r.in0.resize(2 * n, view.x);
  return r;
}

Records mandelbrot_inputs(std::size_t n, const RecordParams&, std::uint64_t) {
  return view_inputs(n, {-2.5, -1.25, 1.0, 1.25});
}

Records julia_inputs(std::size_t n, const RecordParams&, std::uint64_t) {
  return view_inputs(n, {-1.6, -1.0, 1.6, 1.0});
}

// The box [-1.5, 1.5]^3 of the slice, at n samples: a square image of cbrt(n)^2 pixels, each with
// cbrt(n) depths, padded with the box's corner.
Records quat_julia_inputs(std::size_t n, const RecordParams&, std::uint64_t) {
  const auto side =
      static_cast<std::size_t>(std::max(1.0, std::floor(std::cbrt(static_cast<double>(n)))));
  Records r = volume_inputs(side, side, side, {-1.5, -1.5, 1.5, 1.5}, 1.5);
  r.count = n;
  r.in0.resize(3 * n, -1.5);
  return r;
}

// --- oracles -----------------------------------------------------------------------------------

double escape_count(std::complex<double> z, std::complex<double> c, double limit) {
  double k = 0;
  while (k < limit && std::norm(z) <= 4) {
    z = z * z + c;
    k += 1;
  }
  return k;
}

// An escape count either matches the float64 iteration's or not: 1 for a mismatch, so the mean
// is the fraction of pixels that differ (orbits near the set's boundary are chaotic, and any
// rounding difference eventually changes their count).
double mandelbrot_error(const RecordParams& params, const double* in0, const double*, const double*,
                        const double* out) {
  return out[0] == escape_count(0, {in0[0], in0[1]}, params[0]) ? 0 : 1;
}

// The same iteration over GLM's quaternions in double: q * q is GLM's Hamilton product.
double quat_escape_count(glm::dquat q, const glm::dquat& c, double limit) {
  double k = 0;
  while (k < limit && glm::dot(q, q) <= 4) {
    q = q * q + c;
    k += 1;
  }
  return k;
}

glm::dquat slice_point(const RecordParams& params, const double* in0) {
  return {in0[0], in0[1], in0[2], static_cast<double>(params[5])};
}

glm::dquat quat_julia_c(const RecordParams& params) {
  return {static_cast<double>(params[4]), static_cast<double>(params[1]),
          static_cast<double>(params[2]), static_cast<double>(params[3])};
}

double quat_julia_error(const RecordParams& params, const double* in0, const double*, const double*,
                        const double* out) {
  return out[0] == quat_escape_count(slice_point(params, in0), quat_julia_c(params), params[0]) ? 0
                                                                                                : 1;
}

double julia_error(const RecordParams& params, const double* in0, const double*, const double*,
                   const double* out) {
  return out[0] == escape_count({in0[0], in0[1]}, {params[1], params[2]}, params[0]) ? 0 : 1;
}

// --- references --------------------------------------------------------------------------------

void mandelbrot_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  out[0] = static_cast<double>(Lib{}.escape_iterations(glm::vec2(0), F::v2(in0), p[0]));
}
void julia_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  out[0] = static_cast<double>(Lib{}.escape_iterations(F::v2(in0), glm::vec2(p[1], p[2]), p[0]));
}

void quat_julia_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  const Lib::vec4 q0(F::s(in0 + 1), F::s(in0 + 2), p[5], F::s(in0));
  out[0] = static_cast<double>(
      Lib{}.quat_escape_iterations(q0, Lib::vec4(p[1], p[2], p[3], p[4]), p[0]));
}

const RecordParams kFractal = fractal_params(256);
const RecordParams kQuatJulia = quat_julia_params(64);

const std::array kKernels{
    RecordKernel{.name = "mandelbrot",
                 .group = kGroup,
                 .formula = "z <- z^2 + c from z = 0, until |z| > 2",
                 .glsl = "escape_iterations",
                 .shader = "mandelbrot.comp",
                 .in0 = 2,
                 .out = 1,
                 .flops = 11,
                 .error_bound = 0.02,
                 .error_unit = kMismatch,
                 .error_bound_why = "escape counts of orbits near the boundary are chaotic: any "
                                    "rounding difference changes them; measured 0.2-0.5% of pixels "
                                    "differ from float64 at 256 iterations",
                 .bound_on_mean = true,
                 .default_params = kFractal,
                 .inputs = mandelbrot_inputs,
                 .reference = mandelbrot_ref,
                 .error = mandelbrot_error},
    RecordKernel{.name = "julia",
                 .group = kGroup,
                 .formula = "z <- z^2 + c from z = pixel, c = -0.8 + 0.156i",
                 .glsl = "escape_iterations",
                 .shader = "julia.comp",
                 .in0 = 2,
                 .out = 1,
                 .flops = 11,
                 .error_bound = 0.05,
                 .error_unit = kMismatch,
                 .error_bound_why = "as mandelbrot",
                 .bound_on_mean = true,
                 .default_params = kFractal,
                 .inputs = julia_inputs,
                 .reference = julia_ref,
                 .error = julia_error},
    RecordKernel{.name = "quat_julia",
                 .group = kGroup,
                 .formula = "q <- q^2 + c over quaternions from q = (x, y, z, 0) of the slice k = "
                            "0, c = -0.291 - 0.399i + 0.339j + 0.437k",
                 .glsl = "quat_escape_iterations",
                 .shader = "quat_julia.comp",
                 .in0 = 3,
                 .out = 1,
                 .flops = 23,
                 .error_bound = 0.05,
                 .error_unit = kMismatch,
                 .error_bound_why = "as mandelbrot, over the samples of the slice's volume",
                 .bound_on_mean = true,
                 .default_params = kQuatJulia,
                 .inputs = quat_julia_inputs,
                 .reference = quat_julia_ref,
                 .error = quat_julia_error},
};

}  // namespace

std::span<const RecordKernel> fractal_kernels() { return kKernels; }

}  // namespace rotbench::catalogue
