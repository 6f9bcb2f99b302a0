#include "suite/dump.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include <nlohmann/json.hpp>

#include "accuracy/record_errors.hpp"
#include "common/error.hpp"
#include "math/oracle.hpp"
#include "report/npy.hpp"
#include "report/output.hpp"

namespace rotbench {

namespace {

// The case's folder: its name with '/' as '_' (gpu/quat_fast/soa/1000 -> gpu_quat_fast_soa_1000).
std::filesystem::path case_folder(const std::filesystem::path& dir, const std::string& name) {
  std::string folder = name;
  std::replace(folder.begin(), folder.end(), '/', '_');
  std::filesystem::path d = dir / folder;
  std::error_code ec;
  std::filesystem::create_directories(d, ec);
  if (ec) throw Error(ExitCode::usage, "cannot create '" + d.string() + "': " + ec.message());
  return d;
}

// The intrinsic axis order of an Euler kernel's params 0-2, as the convention names it ("XYZ").
std::string axis_order(const RecordParams& params) {
  std::string order;
  for (std::size_t k = 0; k < 3; ++k) order += static_cast<char>('X' + static_cast<int>(params[k]));
  return order;
}

}  // namespace

void dump_point_case(const std::filesystem::path& dir, const std::string& name,
                     const PointKernel& kernel, Layout layout, std::span<const glm::vec3> points,
                     const Transform& transform, const PointParams& params,
                     std::span<const float> output) {
  const std::filesystem::path d = case_folder(dir, name);
  const std::size_t n = points.size();
  const auto dim = static_cast<std::size_t>(kernel.dim);
  std::vector<float> in(n * dim), out(n * dim);
  std::vector<double> oracle(n * dim);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 o = decode_point(layout, kernel.dim, output, n, i);
    const glm::dvec3 r =
        math::oracle_rotate(transform.rotation, glm::dvec3(points[i])) + transform.translation;
    for (std::size_t c = 0; c < dim; ++c) {
      in[i * dim + c] = points[i][static_cast<int>(c)];
      out[i * dim + c] = o[static_cast<int>(c)];
      oracle[i * dim + c] = r[static_cast<int>(c)];
    }
  }
  const glm::dquat& rotation = transform.rotation;
  const std::array<double, 4> q{rotation.x, rotation.y, rotation.z, rotation.w};
  const std::array<double, 3> t{transform.translation.x, transform.translation.y,
                                transform.translation.z};
  write_npy(d / "input.npy", in, {n, dim});
  write_npy(d / "output.npy", out, {n, dim});
  write_npy(d / "oracle.npy", oracle, {n, dim});
  write_npy(d / "rotation_xyzw.npy", q, {4});
  write_npy(d / "translation.npy", t, {3});
  write_npy(d / "params.npy", std::span<const float>(&params[0].x, 16), {4, 4});
}

void dump_record_case(const std::filesystem::path& dir, const std::string& name,
                      const RecordKernel& kernel, const RecordParams& params,
                      const Records& records, std::span<const double> output, std::uint64_t seed) {
  const std::filesystem::path d = case_folder(dir, name);
  const std::size_t n = records.count;
  const auto width = [](int scalars) { return static_cast<std::size_t>(scalars); };
  nlohmann::ordered_json files;
  write_npy(d / "in0.npy", records.in0, {n, width(kernel.in0)});
  files["in0.npy"] = "the first input stream, " + std::to_string(kernel.in0) + " per element";
  if (kernel.in1 > 0) {
    write_npy(d / "in1.npy", records.in1, {n, width(kernel.in1)});
    files["in1.npy"] = "the second input stream, " + std::to_string(kernel.in1) + " per element";
  }
  if (kernel.truth_size > 0) {
    write_npy(d / "truth.npy", records.truth, {n, width(kernel.truth_size)});
    files["truth.npy"] =
        "what the oracle measures against: the exact values the inputs were rounded from";
  }
  write_npy(d / "output.npy", output, {n, width(kernel.out)});
  files["output.npy"] = "the device's output";
  write_npy(d / "reference.npy", reference_output(kernel, params, records), {n, width(kernel.out)});
  files["reference.npy"] = "the CPU reference's output: the same shaders/lib text, compiled here";
  std::vector<double> errors(n);
  for (std::size_t i = 0; i < n; ++i) errors[i] = element_error(kernel, params, records, output, i);
  write_npy(d / "error.npy", errors, {n});
  files["error.npy"] = "each output's error against the float64 oracle, in " +
                       std::string(kernel.error_unit) + " (NaN: not written)";
  nlohmann::ordered_json meta{{"kernel", kernel.name},
                              {"group", kernel.group},
                              {"formula", kernel.formula},
                              {"glsl", kernel.glsl},
                              {"precision", to_string(kernel.precision)},
                              {"elements", n},
                              {"seed", seed},
                              {"params", params},
                              {"error_unit", kernel.error_unit},
                              {"error_bound", kernel.error_bound},
                              {"error_bound_on", kernel.bound_on_mean ? "mean" : "max"},
                              {"files", files}};
  if (kernel.euler_order) meta["euler_order"] = axis_order(params);
  write_output(d / "kernel.json", meta.dump(2) + "\n");
}

}  // namespace rotbench
