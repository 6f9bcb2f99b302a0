// rotbench_worst_case: the largest error each kernel's float CPU reference makes against its
// float64 oracle, found by search. The CPU reference is the shaders/lib text the devices compile,
// so its worst inputs are the ones to confirm on each device (tests/test_worst_cases_gpu.cpp
// runs every one of them there, validation on).
//
// Random restarts: --restarts batches of --elements inputs from the kernel's own generator, each
// with its own seed (the hard cases first, then random). Then local steps from the --keep worst
// of them: each input scalar the oracle reads as it is (a point's coordinates, an angle, a
// rotation vector, an interpolation parameter: RecordKernel::steppable_in0, steppable_in1)
// moved by +-1, 2, 4 and 16 ulps, and the exact rotation a point kernel's case or a catalogue
// element is made from (RecordKernel::record_of_rotation) turned by as many 2^-24 rad about each
// axis, the element made from it again; any step that raises the error is kept, until none
// does. The search follows Zimmermann et al.'s libm accuracy tables in spirit: the largest
// known error, with its input, beside the derived bound.
//
// A catalogue kernel with a division, square root or normalize is searched a second time on the
// worst conformant driver (RecordKernel::rules_reference, math/rules_float.hpp): each input under
// eight patterns of the adversary's displacements, the pattern then stepped with the inputs.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "accuracy/error_stats.hpp"
#include "accuracy/inputs.hpp"
#include "accuracy/record_errors.hpp"
#include "catalogue/catalogue.hpp"
#include "catalogue/records.hpp"
#include "common/error.hpp"
#include "kernels/kernel.hpp"
#include "math/rules_float.hpp"
#include "report/output.hpp"

namespace rotbench {
namespace {

constexpr std::array kUlpSteps{1, -1, 2, -2, 4, -4, 16, -16};

// One candidate input and its error.
struct Candidate {
  double error = -1;
  Records record;         // one element (record kernels)
  glm::dquat rotation{};  // point kernels
  glm::vec3 point{};
  std::uint64_t pattern = 0;  // the math::Adversary's, on the worst conformant driver
};

struct Options {
  int restarts = 64;
  std::size_t elements = 1 << 18;
  std::size_t keep = 8;
  int max_rounds = 200;
  std::uint64_t seed = 1;
};

// x moved by k ulps of its precision.
double step_ulps(double x, int k, Precision precision) {
  for (int i = 0; i < std::abs(k); ++i) {
    if (precision == Precision::f32) {
      x = std::nextafter(static_cast<float>(x), k > 0 ? INFINITY : -INFINITY);
    } else {
      x = std::nextafter(x, k > 0 ? INFINITY : -INFINITY);
    }
  }
  return x;
}

// Record element i of r as a one-element Records.
Records element(const RecordKernel& k, const Records& r, std::size_t i) {
  const auto slice = [i](const std::vector<double>& v, int width) {
    const auto w = static_cast<std::size_t>(width);
    return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(i * w),
                               v.begin() + static_cast<std::ptrdiff_t>((i + 1) * w));
  };
  Records one;
  one.count = 1;
  one.in0 = slice(r.in0, k.in0);
  if (k.in1 > 0) one.in1 = slice(r.in1, k.in1);
  if (k.truth_size > 0) one.truth = slice(r.truth, k.truth_size);
  return one;
}

// Element i's error in `out`, a NaN (an output not finite) as the largest.
double searched_error(const RecordKernel& k, const Records& r, const std::vector<double>& out,
                      std::size_t i) {
  const double e = element_error(k, k.default_params, r, out, i);
  return std::isnan(e) ? INFINITY : e;
}

double record_error(const RecordKernel& k, const Records& one) {
  return searched_error(k, one, reference_output(k, k.default_params, one), 0);
}

// The same on the worst conformant driver (RecordKernel::rules_reference), its adversary's
// displacements drawn from `pattern`.
double rules_error(const RecordKernel& k, const Records& one, std::uint64_t pattern) {
  return searched_error(k, one, rules_reference_output(k, k.default_params, one, pattern), 0);
}

// The adversary's patterns each input is tried under: every displacement up, every one down, and
// six of random signs.
constexpr std::array<std::uint64_t, 8> kPatterns{0, 1, 2, 3, 4, 5, 6, 7};

// Another pattern of random signs, a step away from p.
std::uint64_t next_pattern(std::uint64_t p, int k) {
  return kPatterns.size() + (p * 31 + static_cast<std::uint64_t>(k + 17)) % 1000003;
}

// Keeps the `keep` largest of the candidates offered.
class Best {
 public:
  explicit Best(std::size_t keep) : keep_(keep) {}
  void offer(Candidate c) {
    if (all_.size() == keep_ && c.error <= all_.back().error) return;
    all_.push_back(std::move(c));
    std::sort(all_.begin(), all_.end(),
              [](const Candidate& a, const Candidate& b) { return a.error > b.error; });
    if (all_.size() > keep_) all_.pop_back();
  }
  std::vector<Candidate>& all() { return all_; }

 private:
  std::size_t keep_;
  std::vector<Candidate> all_;
};

// Hill-climbs from c: tries every step of every steppable scalar, keeps the best that raises
// the error, and stops when none does.
void climb(Candidate& c, const Options& o, std::size_t scalars,
           const std::function<double(Candidate&, std::size_t, int)>& try_step) {
  for (int round = 0; round < o.max_rounds; ++round) {
    Candidate best = c;
    for (std::size_t s = 0; s < scalars; ++s) {
      for (int k : kUlpSteps) {
        Candidate next = c;
        next.error = try_step(next, s, k);
        if (next.error > best.error) best = std::move(next);
      }
    }
    if (best.error <= c.error) return;
    c = std::move(best);
  }
}

struct Found {
  Candidate worst;
  std::size_t searched = 0;
  std::string steps;
};

// A rotation moved by k ulps (2^-24 rad each) about axis s: about z only for a 2D kernel.
glm::dquat turn(const glm::dquat& q, std::size_t s, int k) {
  glm::dvec3 axis(0);
  axis[static_cast<int>(s)] = 1;
  return glm::normalize(q * glm::angleAxis(k * 0x1p-24, axis));
}

// rules: on the worst conformant driver (rules_error), each input under every pattern of
// kPatterns, with as many evaluations in all as the CPU reference's search.
Found search_record(const RecordKernel& k, const Options& o, bool rules) {
  // The chains run their K steps per element: as many steps in all as the others' elements.
  std::size_t n = k.group == "chain" ? std::max<std::size_t>(64, o.elements / 1000) : o.elements;
  if (rules) n = std::max<std::size_t>(16, n / kPatterns.size());
  Best best(o.keep);
  Found f;
  for (int r = 0; r < o.restarts; ++r) {
    const Records records = k.inputs(n, k.default_params, o.seed * 1000003 + r);
    if (rules) {
      for (std::size_t i = 0; i < records.count; ++i) {
        const Records one = element(k, records, i);
        for (std::uint64_t p : kPatterns) best.offer({rules_error(k, one, p), one, {}, {}, p});
      }
      f.searched += records.count * kPatterns.size();
      continue;
    }
    const std::vector<double> out = reference_output(k, k.default_params, records);
    for (std::size_t i = 0; i < records.count; ++i) {
      best.offer({searched_error(k, records, out, i), element(k, records, i), {}, {}});
    }
    f.searched += records.count;
  }
  // The steppable scalars in order: in0's, in1's, then the truth's rotation about x, y and z.
  const std::size_t in0 = k.steppable_in0 ? static_cast<std::size_t>(k.in0) : 0;
  const std::size_t in1 = k.steppable_in1 ? static_cast<std::size_t>(k.in1) : 0;
  const std::size_t axes = k.record_of_rotation != nullptr ? 3 : 0;
  std::vector<std::string> stepped;
  if (in0 > 0) stepped.emplace_back("in0 by ulps");
  if (in1 > 0) stepped.emplace_back("in1 by ulps");
  if (axes > 0) stepped.emplace_back("the truth's rotation about x, y, z");
  // On the worst conformant driver: another random pattern, then each loose operation's sign
  // flipped alone (the pattern as a mask), for as many operations as the kernel's evaluation has.
  std::size_t flips = 0;
  if (rules) {
    stepped.emplace_back("the adversary's pattern and each operation's sign");
    rules_error(k, best.all().front().record, 0);
    flips = std::min<std::size_t>(63, math::Adversary::operations());
  }
  f.steps = stepped.empty() ? "none (restarts only)" : stepped.front();
  for (std::size_t i = 1; i < stepped.size(); ++i) f.steps += ", " + stepped[i];
  const std::size_t pattern_step = in0 + in1 + axes;
  const std::size_t scalars = pattern_step + (rules ? 1 + flips : 0);
  if (scalars > 0) {
    for (Candidate& c : best.all()) {
      climb(c, o, scalars, [&](Candidate& next, std::size_t s, int u) {
        Records& r = next.record;
        if (s > pattern_step) {
          if (u != 1) return -1.0;  // a flip has one step
          next.pattern =
              math::Adversary::as_mask(next.pattern) ^ (std::uint64_t{1} << (s - pattern_step - 1));
        } else if (s == pattern_step) {
          next.pattern = next_pattern(next.pattern, u);
        } else if (s < in0) {
          r.in0[s] = step_ulps(r.in0[s], u, k.precision);
        } else if (s < in0 + in1) {
          r.in1[s - in0] = step_ulps(r.in1[s - in0], u, k.precision);
        } else {
          // The streams the rotation does not make (a per-point kernel's point) stay.
          Records remade;
          remade.count = 1;
          k.record_of_rotation(turn(catalogue::quat_at(r.truth.data()), s - in0 - in1, u), remade);
          if (remade.in0.empty()) remade.in0 = r.in0;
          if (remade.in1.empty()) remade.in1 = r.in1;
          r = std::move(remade);
        }
        ++f.searched;
        return rules ? rules_error(k, r, next.pattern) : record_error(k, r);
      });
    }
  }
  f.worst =
      *std::max_element(best.all().begin(), best.all().end(),
                        [](const Candidate& a, const Candidate& b) { return a.error < b.error; });
  return f;
}

// A point kernel's error at one point and rotation: its params built from the rotation as a case
// builds them, its reference against the oracle, in eps |v|.
Found search_point(const PointKernel& k, const Options& o) {
  Best best(o.keep);
  Found f;
  std::vector<glm::vec3> special = special_points(k.dim);
  for (int r = 0; r < o.restarts; ++r) {
    const std::uint64_t seed = o.seed * 1000003 + static_cast<std::uint64_t>(r);
    std::vector<glm::vec3> points = random_points(o.elements / 16, k.dim, seed);
    points.insert(points.end(), special.begin(), special.end());
    for (const TransformCase& c : transform_cases(k.dim, seed)) {
      for (const glm::vec3& v : points) {
        best.offer({reference_error(k, c.transform.rotation, v), {}, c.transform.rotation, v});
      }
      f.searched += points.size();
    }
  }
  f.steps =
      k.dim == 3 ? "point by ulps, rotation about x, y, z" : "point by ulps, rotation about z";
  const auto coordinates = static_cast<std::size_t>(k.dim);
  const std::size_t axes = k.dim == 3 ? 3 : 1;
  for (Candidate& c : best.all()) {
    climb(c, o, coordinates + axes, [&](Candidate& next, std::size_t s, int u) {
      if (s < coordinates) {
        const int i = static_cast<int>(s);
        next.point[i] = static_cast<float>(step_ulps(next.point[i], u, Precision::f32));
      } else {
        next.rotation = turn(next.rotation, k.dim == 3 ? s - coordinates : 2, u);
      }
      ++f.searched;
      return reference_error(k, next.rotation, next.point);
    });
  }
  f.worst =
      *std::max_element(best.all().begin(), best.all().end(),
                        [](const Candidate& a, const Candidate& b) { return a.error < b.error; });
  return f;
}

nlohmann::ordered_json record_json(const RecordKernel& k, const Found& f, bool rules) {
  const Records& r = f.worst.record;
  nlohmann::ordered_json input{{"in0", r.in0}};
  if (k.in1 > 0) input["in1"] = r.in1;
  if (k.truth_size > 0) input["truth"] = r.truth;
  nlohmann::ordered_json out{{"kernel", k.name},
                             {"kind", "record"},
                             {"error", f.worst.error},
                             {"error_unit", k.error_unit},
                             {"error_bound", k.error_bound},
                             {"bound_over_worst", k.error_bound / f.worst.error},
                             {"searched", f.searched},
                             {"steps", f.steps},
                             {"input", input}};
  if (rules) out["pattern"] = f.worst.pattern;
  return out;
}

nlohmann::ordered_json point_json(const PointKernel& k, const Found& f) {
  const glm::dquat& q = f.worst.rotation;
  const glm::vec3& v = f.worst.point;
  return {{"kernel", k.name},
          {"kind", "point"},
          {"error", f.worst.error},
          {"error_unit", "eps |v|"},
          {"error_bound", k.error_bound_eps},
          {"bound_over_worst", k.error_bound_eps / f.worst.error},
          {"searched", f.searched},
          {"steps", f.steps},
          {"input", {{"rotation_xyzw", {q.x, q.y, q.z, q.w}}, {"point", {v.x, v.y, v.z}}}}};
}

// The kernels searched: every point kernel but the copies and diagnostic builds, and every record
// kernel whose bound is on the largest error (not the fractals', on the mean) but the *_builtin
// builds, whose CPU reference is their base kernel's.
std::vector<std::string> default_kernels() {
  std::vector<std::string> out;
  for (const PointKernel& k : kernels()) {
    if (!k.is_copy() && !k.diagnostic) out.emplace_back(k.name);
  }
  for (const RecordKernel& k : record_kernels()) {
    if (!k.bound_on_mean && k.variant_of.empty()) out.emplace_back(k.name);
  }
  return out;
}

int run(int argc, char** argv) {
  CLI::App app{
      "The worst error of each kernel's CPU reference against its float64 oracle, found "
      "by random restarts and local steps of a few ulps."};
  Options o;
  std::string names;
  std::string json;
  app.add_option("--kernels", names, "comma-separated kernels (default: every one with a bound)");
  app.add_option("--restarts", o.restarts, "batches of generated inputs, each with its own seed")
      ->check(CLI::Range(1, 100000));
  app.add_option("--elements", o.elements, "inputs per batch")->check(CLI::Range(16, 1 << 26));
  app.add_option("--keep", o.keep, "the worst inputs that local steps start from")
      ->check(CLI::Range(1, 1000));
  app.add_option("--seed", o.seed, "seed of the first batch");
  app.add_option("--json", json, "write the worst cases here");
  CLI11_PARSE(app, argc, argv);

  std::vector<std::string> selected;
  if (names.empty()) {
    selected = default_kernels();
  } else {
    for (std::size_t at = 0; at <= names.size();) {
      const std::size_t comma = std::min(names.find(',', at), names.size());
      selected.push_back(names.substr(at, comma - at));
      at = comma + 1;
    }
  }
  for (const std::string& name : selected) {
    const PointKernel* pk = find_kernel(name);
    const RecordKernel* rk = find_record_kernel(name);
    if ((pk == nullptr && rk == nullptr) || (pk != nullptr && pk->is_copy()) ||
        (rk != nullptr && rk->bound_on_mean)) {
      std::fprintf(stderr,
                   "rotbench_worst_case: '%s' is not a kernel with a bound on its largest "
                   "error (see rotbench kernels)\n",
                   name.c_str());
      return 2;
    }
  }

  // Before the search: a file in a folder that exists and can be written in, or a stream
  // (report/output.hpp); `-` writes the JSON to stdout, and the table goes to stderr.
  std::optional<OutputTarget> target;
  if (!json.empty()) {
    try {
      target = output_target(json, "--json");
    } catch (const Error& e) {
      const std::filesystem::path folder = std::filesystem::path(json).parent_path();
      const std::filesystem::path in = folder.empty() ? "." : folder;
      if (!std::filesystem::is_directory(in) || ::access(in.c_str(), W_OK) != 0) {
        std::fprintf(stderr,
                     "rotbench_worst_case: cannot write --json '%s': '%s' is not a folder "
                     "this user can write in\n",
                     json.c_str(), in.c_str());
      } else {
        std::fprintf(stderr, "rotbench_worst_case: %s\n", e.what());
      }
      return 2;
    }
    if (target->fd == STDOUT_FILENO) route_stdout_to_stderr();
  }

  // Each search on its own, two at a time: the results do not depend on the order. A kernel
  // with a rules_reference is searched twice: on the CPU reference, and on the worst conformant
  // driver.
  struct Job {
    std::string name;
    bool rules = false;
  };
  std::vector<Job> jobs;
  jobs.reserve(2 * selected.size());
  for (const std::string& name : selected) jobs.push_back({name});
  for (const std::string& name : selected) {
    const RecordKernel* rk = find_record_kernel(name);
    if (rk != nullptr && rk->rules_reference != nullptr) jobs.push_back({name, true});
  }
  std::vector<nlohmann::ordered_json> results(jobs.size());
  std::mutex print;
  std::size_t next = 0;
  const auto worker = [&] {
    for (;;) {
      std::size_t i = 0;
      {
        const std::lock_guard lock(print);
        if (next == jobs.size()) return;
        i = next++;
      }
      const Job& job = jobs[i];
      if (const PointKernel* pk = find_kernel(job.name)) {
        results[i] = point_json(*pk, search_point(*pk, o));
      } else {
        const RecordKernel& rk = *find_record_kernel(job.name);
        results[i] = record_json(rk, search_record(rk, o, job.rules), job.rules);
      }
      const std::lock_guard lock(print);
      std::printf("%-20s %-7s worst %8.4g %-16s bound %6.4g (%.2fx) over %zu inputs\n",
                  job.name.c_str(), job.rules ? "rules" : "cpu", results[i]["error"].get<double>(),
                  results[i]["error_unit"].get<std::string>().c_str(),
                  results[i]["error_bound"].get<double>(),
                  results[i]["bound_over_worst"].get<double>(),
                  results[i]["searched"].get<std::size_t>());
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> threads;
  const unsigned count = std::max(1U, std::min(2U, std::thread::hardware_concurrency()));
  for (unsigned t = 0; t < count; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();

  bool within = true;
  for (const auto& r : results) within = within && r["bound_over_worst"].get<double>() >= 1;
  std::vector<nlohmann::ordered_json> cpu, rules;
  for (std::size_t i = 0; i < jobs.size(); ++i) (jobs[i].rules ? rules : cpu).push_back(results[i]);
  if (!json.empty()) {
    nlohmann::ordered_json out{
        {"command", "rotbench_worst_case" +
                        std::string(names.empty() ? "" : " --kernels " + names) + " --restarts " +
                        std::to_string(o.restarts) + " --elements " + std::to_string(o.elements) +
                        " --keep " + std::to_string(o.keep) + " --seed " + std::to_string(o.seed)},
        {"kernels", cpu},
        {"worst_conformant_driver", rules}};
    try {
      write_output(*target, out.dump(1) + "\n");
    } catch (const Error& e) {
      std::fprintf(stderr, "rotbench_worst_case: %s\n", e.what());
      return 2;
    }
  }
  if (!within) std::fprintf(stderr, "rotbench_worst_case: an error above its bound\n");
  return within ? 0 : 1;
}

}  // namespace
}  // namespace rotbench

int main(int argc, char** argv) {
  try {
    return rotbench::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotbench_worst_case: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "rotbench_worst_case: an unknown error\n");
  }
  return 1;
}
