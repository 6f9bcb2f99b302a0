#include "claims/claims.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>

#include "accuracy/inputs.hpp"
#include "accuracy/record_errors.hpp"
#include "catalogue/catalogue.hpp"
#include "common/error.hpp"
#include "math/glsl.hpp"
#include "report/npy.hpp"
#include "runner/record_run.hpp"
#include "vk/drivers.hpp"

namespace rotbench::claims {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEpsilon = 0x1p-23;

// Runs a record kernel once on the device over `records` and returns its checked output.
std::vector<double> run_on_device(const vk::Context& context, const RecordKernel& kernel,
                                  const RecordParams& params, const Records& records) {
  RecordRun run(context, kernel, records.count);
  run.set_inputs(records);
  run.set_params(params);
  run.poison_output();
  run.run();
  std::vector<double> out = run.output();
  if (measure_records(kernel, params, records, out).unwritten > 0) {
    throw Error(ExitCode::failure, std::string(kernel.name) + " left output unwritten");
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

glm::dquat quat_of(const double* p) { return {p[3], p[0], p[1], p[2]}; }

}  // namespace

// K steps composed per element, renormalised never, every step, or every 100 steps; the angle
// error against the exact K-fold rotation and how far the result left the group.
nlohmann::json composition_drift(const vk::Context& context, const Options& options) {
  const std::vector<int> steps = options.quick ? std::vector<int>{1, 10, 100, 1000}
                                               : std::vector<int>{1, 10, 100, 1000, 10000, 100000};
  const std::size_t elements = options.quick ? 64 : 256;
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json skipped = nlohmann::json::array();
  for (const RecordKernel& k : record_kernels()) {
    if (k.group != "chain") continue;
    if (const auto why = missing_feature(context.info(), k)) {
      skipped.push_back({{"kernel", k.name}, {"reason", *why}});
      continue;
    }
    for (int every : {0, 1, 100}) {
      for (int K : steps) {
        if (every > K) continue;
        const RecordParams params = catalogue::chain_params(K, every);
        const Records records = k.inputs(elements, params, options.seed);
        const std::vector<double> out = run_on_device(context, k, params, records);
        std::vector<double> angle;
        Drift worst;
        for (std::size_t i = 0; i < elements; ++i) {
          const double* o = out.data() + i * static_cast<std::size_t>(k.out);
          angle.push_back(k.error(params, records.in0.data() + i * static_cast<std::size_t>(k.in0),
                                  nullptr, records.truth.data() + i * 4, o) *
                          kEpsilon * K);
          worst.include(k.drift(o));
        }
        rows.push_back({{"kernel", k.name},
                        {"precision", to_string(k.precision)},
                        {"steps", K},
                        {"renormalize_every", every},
                        {"angle_error_max_rad", *std::max_element(angle.begin(), angle.end())},
                        {"angle_error_median_rad", median(angle)},
                        {"scale_drift_max", worst.scale},
                        {"orthogonality_drift_max", worst.orthogonality},
                        {"det_drift_max", worst.det}});
      }
    }
  }
  return {{"elements", elements}, {"rows", rows}, {"skipped", skipped}};
}

// The same pairs (q0, q1), at most 150 degrees apart, on a t grid, through each method on the
// device: the distance of its path from the float64 SLERP path, and how uneven its angular speed
// is ((max - min) / mean of the angle moved per t step; 0 for uniform speed).
nlohmann::json interpolation_paths(const vk::Context& context, const Options& options) {
  const std::size_t pairs = options.quick ? 32 : 200;
  const std::size_t grid = 33;
  Random random(options.seed);
  std::vector<std::pair<glm::dquat, glm::dquat>> qs;
  for (std::size_t p = 0; p < pairs; ++p) {
    const glm::dquat q0 = uniform_rotation(random);
    const glm::dquat axis = uniform_rotation(random);
    const glm::dvec3 k = glm::normalize(glm::dvec3(axis.x, axis.y, axis.z));
    qs.emplace_back(q0, q0 * glm::angleAxis(random.uniform(0.2, 2.6), k));
  }
  math::Glsl<double> lib;
  const auto angles = [&](const glm::dquat& q) {
    return glm::dvec3(lib.quat_to_euler(glm::dvec4(q.x, q.y, q.z, q.w), 0, 1, 2));
  };
  nlohmann::json methods = nlohmann::json::array();
  for (std::string_view name : {"slerp", "nlerp", "euler_lerp", "mat3_lerp"}) {
    const RecordKernel& k = *find_record_kernel(name);
    Records r;
    r.count = pairs * grid;
    for (const auto& [q0, q1] : qs) {
      for (std::size_t j = 0; j < grid; ++j) {
        const auto f = [](double x) { return static_cast<double>(static_cast<float>(x)); };
        if (name == "euler_lerp") {
          for (const glm::dvec3& e : {angles(q0), angles(q1)})
            r.in0.insert(r.in0.end(), {f(e.x), f(e.y), f(e.z)});
        } else if (name == "mat3_lerp") {
          for (const glm::dquat& q : {q0, q1}) {
            const glm::dmat3 m = glm::mat3_cast(q);
            for (int c = 0; c < 3; ++c)
              r.in0.insert(r.in0.end(), {f(m[c][0]), f(m[c][1]), f(m[c][2])});
          }
        } else {
          r.in0.insert(r.in0.end(),
                       {f(q0.x), f(q0.y), f(q0.z), f(q0.w), f(q1.x), f(q1.y), f(q1.z), f(q1.w)});
        }
        r.in1.push_back(static_cast<double>(j) / static_cast<double>(grid - 1));
      }
    }
    const std::vector<double> out = run_on_device(context, k, k.default_params, r);
    std::vector<double> deviation, unevenness;
    nlohmann::json example = nlohmann::json::array();
    for (std::size_t p = 0; p < pairs; ++p) {
      const auto& [q0, q1] = qs[p];
      const double total = catalogue::rotation_distance(q0, q1);
      double worst = 0;
      std::vector<double> step;
      for (std::size_t j = 0; j < grid; ++j) {
        const double t = static_cast<double>(j) / static_cast<double>(grid - 1);
        const glm::dquat got = quat_of(out.data() + 4 * (p * grid + j));
        worst = std::max(worst, catalogue::rotation_distance(got, catalogue::slerp(q0, q1, t)));
        if (j > 0)
          step.push_back(
              catalogue::rotation_distance(got, quat_of(out.data() + 4 * (p * grid + j - 1))));
        if (p == 0) example.push_back(catalogue::rotation_distance(q0, got) / total);
      }
      deviation.push_back(worst);
      double mean = 0;
      for (double s : step) mean += s / static_cast<double>(step.size());
      const auto [lo, hi] = std::minmax_element(step.begin(), step.end());
      unevenness.push_back(mean > 0 ? (*hi - *lo) / mean : 0);
    }
    methods.push_back(
        {{"method", name},
         {"path_deviation_max_rad", *std::max_element(deviation.begin(), deviation.end())},
         {"path_deviation_median_rad", median(deviation)},
         {"speed_unevenness_max", *std::max_element(unevenness.begin(), unevenness.end())},
         {"speed_unevenness_median", median(unevenness)},
         {"example_fraction_of_angle", example}});
  }
  return {{"pairs", pairs}, {"grid", grid}, {"methods", methods}};
}

// At theta_y -> pi/2 (R = Rx Ry Rz) the Jacobian's determinant, cos theta_y, goes to zero and the
// axes that theta_x and theta_z turn about become one; the device's extraction flags the lock and
// stays correct as a matrix.
nlohmann::json gimbal_lock(const vk::Context& context) {
  math::Glsl<double> lib;
  const glm::dvec3 base(0.7, 0.0, -0.4);
  nlohmann::json jacobian = nlohmann::json::array();
  for (double degrees : {0.0, 30.0, 60.0, 80.0, 89.0, 89.9, 90.0}) {
    glm::dvec3 t = base;
    t.y = degrees * kPi / 180;
    // Angular velocity per angle: w_x = e_x, w_y = Rx e_y, w_z = Rx Ry e_z (columns of the
    // partial products), exact rather than by differences.
    const glm::dmat3 rx = lib.axis_rotation(0, std::cos(t.x), std::sin(t.x));
    const glm::dmat3 ry = lib.axis_rotation(1, std::cos(t.y), std::sin(t.y));
    const glm::dvec3 wx(1, 0, 0), wy = rx[1], wz = (rx * ry)[2];
    jacobian.push_back({{"theta_y_degrees", degrees},
                        {"det", glm::dot(wx, glm::cross(wy, wz))},
                        {"angle_between_x_and_z_axes_degrees",
                         std::acos(std::clamp(glm::dot(wx, wz), -1.0, 1.0)) * 180 / kPi}});
  }
  const RecordKernel& k = *find_record_kernel("mat3_to_euler");
  const RecordParams params = catalogue::euler_params(*math::parse_euler_order("XYZ"));
  const std::vector<double> offsets{1e-1, 1e-3, 1e-5, 1e-6, 1e-7, 0};
  Records r;
  r.count = offsets.size();
  for (double d : offsets) {
    const glm::dmat3 m = catalogue::euler_matrix({0, 1, 2}, {base.x, kPi / 2 - d, base.z});
    for (int c = 0; c < 3; ++c) {
      for (int row = 0; row < 3; ++row)
        r.in0.push_back(static_cast<double>(static_cast<float>(m[c][row])));
    }
    const glm::dquat q = glm::quat_cast(m);
    r.truth.insert(r.truth.end(), {q.x, q.y, q.z, q.w});
  }
  const std::vector<double> out = run_on_device(context, k, params, r);
  nlohmann::json extraction = nlohmann::json::array();
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    const double* o = out.data() + 4 * i;
    extraction.push_back({{"theta_y_offset_from_90_degrees_rad", offsets[i]},
                          {"angles", {o[0], o[1], o[2]}},
                          {"lock", o[3] != 0},
                          {"matrix_error_eps", k.error(params, r.in0.data() + 9 * i, nullptr,
                                                       r.truth.data() + 4 * i, o)}});
  }
  return {
      {"angles", {base.x, "theta_y", base.z}}, {"jacobian", jacobian}, {"extraction", extraction}};
}

namespace {

void write_png(const std::filesystem::path& png, std::size_t width, std::size_t height,
               const std::vector<unsigned char>& rgb) {
  write_file_atomically(png, [&](std::ostream& os) {
    const auto sink = [](void* stream, void* data, int size) {
      static_cast<std::ostream*>(stream)->write(static_cast<const char*>(data), size);
    };
    if (stbi_write_png_to_func(sink, &os, static_cast<int>(width), static_cast<int>(height), 3,
                               rgb.data(), static_cast<int>(width * 3)) == 0) {
      throw Error(ExitCode::failure, "cannot encode " + png.string());
    }
  });
}

// Escape counts coloured by a smooth polynomial palette (black at 0 and at the limit, so points of
// the set are black), brightness on a log scale of the count: most pixels escape within a few
// iterations.
std::array<double, 3> palette(double count, double limit) {
  const double t = count >= limit ? 1.0 : std::log1p(count) / std::log1p(limit);
  const double u = 1 - t;
  return {9 * u * t * t * t, 15 * u * u * t * t, 8.5 * u * u * u * t};
}

unsigned char byte_of(double v) {
  return static_cast<unsigned char>(std::clamp(v * 255.0, 0.0, 255.0));
}

// The quaternion Julia set's slice k = 0 seen from z = +1.5 down the z axis: each pixel's depth
// samples, front to back; the first that stays bounded for the whole limit is the surface, shaded
// by its depth (near is bright); a pixel whose ray meets no such sample shows, dimmed, the
// palette of its longest orbit.
nlohmann::json quat_julia_image(const vk::Context& context, const Options& options) {
  const std::size_t width = options.quick ? 160 : 480;
  const std::size_t height = options.quick ? 100 : 300;
  const std::size_t depth = options.quick ? 48 : 96;
  const RecordKernel& k = *find_record_kernel("quat_julia");
  const RecordParams& params = k.default_params;
  const Records r = catalogue::volume_inputs(width, height, depth, {-1.6, -1.0, 1.6, 1.0}, 1.5);
  const std::vector<double> out = run_on_device(context, k, params, r);
  const RecordErrors e = measure_records(k, params, r, out);
  std::vector<double> surface(width * height, -1);  // depth index of the surface, or -1
  std::vector<double> deepest(width * height, 0);
  double iterations = 0;
  for (std::size_t p = 0; p < width * height; ++p) {
    for (std::size_t d = 0; d < depth; ++d) {
      const double count = out[p * depth + d];
      iterations += count;
      deepest[p] = std::max(deepest[p], count);
      if (surface[p] < 0 && count >= params[0]) surface[p] = static_cast<double>(d);
    }
  }
  std::vector<unsigned char> rgb(width * height * 3);
  for (std::size_t y = 0; y < height; ++y) {
    for (std::size_t x = 0; x < width; ++x) {
      const std::size_t p = y * width + x;
      std::array<double, 3> c{};
      if (surface[p] >= 0) {
        const double near = 1 - surface[p] / static_cast<double>(depth);
        c = {0.15 + 0.85 * near * near, 0.25 + 0.7 * near * near, 0.45 + 0.55 * near};
      } else {
        c = palette(deepest[p], params[0]);
        for (double& ch : c) ch *= 0.6;
      }
      for (std::size_t ch = 0; ch < 3; ++ch) rgb[3 * p + ch] = byte_of(c[ch]);
    }
  }
  const std::filesystem::path png = options.out / "quat_julia.png";
  write_png(png, width, height, rgb);
  return {{"kernel", k.name},
          {"png", png.filename().string()},
          {"width", width},
          {"height", height},
          {"depth_samples", depth},
          {"iterations_limit", params[0]},
          {"iterations_total", iterations},
          {"pixels_differing_from_float64", e.mean}};
}

}  // namespace

nlohmann::json fractal_images(const vk::Context& context, const Options& options) {
  const std::size_t width = options.quick ? 320 : 1280;
  const std::size_t height = options.quick ? 200 : 800;
  nlohmann::json images = nlohmann::json::array();
  for (const auto& [name, view] : {std::pair{"mandelbrot", glm::dvec4(-2.5, -1.25, 1.5, 1.25)},
                                   std::pair{"julia", glm::dvec4(-1.6, -1.0, 1.6, 1.0)}}) {
    const RecordKernel& k = *find_record_kernel(name);
    const RecordParams& params = k.default_params;
    const Records r = catalogue::pixel_inputs(width, height, view);
    const std::vector<double> out = run_on_device(context, k, params, r);
    const RecordErrors e = measure_records(k, params, r, out);
    std::vector<unsigned char> rgb(width * height * 3);
    double iterations = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      iterations += out[i];
      const std::array<double, 3> c = palette(out[i], params[0]);
      for (std::size_t ch = 0; ch < 3; ++ch) rgb[3 * i + ch] = byte_of(c[ch]);
    }
    const std::filesystem::path png = options.out / (std::string(name) + ".png");
    write_png(png, width, height, rgb);
    images.push_back({{"kernel", name},
                      {"png", png.filename().string()},
                      {"width", width},
                      {"height", height},
                      {"iterations_limit", params[0]},
                      {"iterations_total", iterations},
                      {"pixels_differing_from_float64", e.mean}});
  }
  images.push_back(quat_julia_image(context, options));
  return images;
}

void run_all(const vk::Context& context, const Options& options) {
  std::error_code ec;
  std::filesystem::create_directories(options.out, ec);
  if (ec)
    throw Error(ExitCode::usage, "cannot create '" + options.out.string() + "': " + ec.message());
  nlohmann::json j;
  j["device"] = {{"name", context.info().name},
                 {"driver_info", context.info().driver_info},
                 {"driver_package", vk::driver_package(context.info())},
                 {"api_version", context.info().api_version}};
  j["composition_drift"] = composition_drift(context, options);
  j["interpolation"] = interpolation_paths(context, options);
  j["gimbal_lock"] = gimbal_lock(context);
  j["fractals"] = fractal_images(context, options);
  j["means"] = rotation_means(context, options);
  write_file_atomically(options.out / "claims.json",
                        [&](std::ostream& os) { os << j.dump(2) << "\n"; });
}

}  // namespace rotbench::claims
