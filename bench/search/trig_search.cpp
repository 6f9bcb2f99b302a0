// rotbench_trig_search: the worst cases of shaders/lib/trig.glsl, compiled as C++ (float, no
// contraction, correctly rounded division), against the C library in double.
//
// sin and cos: every float x with |x| <= --max. atan2: every float a in [2^-40, 1] as
// atan2(a, 1) and at its three reflections (atan2(1, a), atan2(a, -1), atan2(1, -a)), then
// --pairs random (y, x) with both exponents random in [-60, 60]. Each function's error is
// reported as max |f - exact| in u = 2^-24 and as max ulps of the exact result, with the input
// where each occurs; --json writes the same. The derived bounds it checks are in
// docs/trig.md.
//
// atan2 is then run on the worst conformant driver (math/rules_float.hpp): its two divisions
// displaced by 2 ulps, both up and both down, and under two patterns of random signs, over every
// 64th float of the line and its reflections and --pairs / 16 random pairs: the bound the
// derivation claims for any conformant driver, where the division takes its whole 2.5 ulp.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "math/glsl.hpp"
#include "report/output.hpp"

namespace {

using rotbench::math::Adversary;
using rotbench::math::PortableTrig;
using rotbench::math::RulesFloat;

constexpr double kU = 0x1p-24;

// The worst error of one function: absolute (in u) and in ulps of the exact result.
struct Worst {
  double abs_u = 0;
  double ulps = 0;
  double abs_at[2] = {0, 0};
  double ulps_at[2] = {0, 0};
  std::uint64_t count = 0;

  void add(double got, double exact, double y, double x) {
    const double err = std::abs(got - exact);
    ++count;
    if (err / kU > abs_u) {
      abs_u = err / kU;
      abs_at[0] = y;
      abs_at[1] = x;
    }
    const auto e = static_cast<float>(exact);
    const double ulp = std::abs(e) >= 0x1p-126F ? std::ldexp(1.0, std::ilogb(e) - 23) : 0x1p-149;
    if (err / ulp > ulps) {
      ulps = err / ulp;
      ulps_at[0] = y;
      ulps_at[1] = x;
    }
  }
  void merge(const Worst& o) {
    if (o.abs_u > abs_u) {
      abs_u = o.abs_u;
      std::copy(o.abs_at, o.abs_at + 2, abs_at);
    }
    if (o.ulps > ulps) {
      ulps = o.ulps;
      std::copy(o.ulps_at, o.ulps_at + 2, ulps_at);
    }
    count += o.count;
  }
};

// Runs body(bits) over [lo, hi) of float bit patterns, split over the machine's cores.
Worst over_floats(std::uint32_t lo, std::uint32_t hi,
                  const std::function<void(Worst&, float)>& body) {
  const unsigned threads = std::max(1U, std::thread::hardware_concurrency());
  std::vector<Worst> part(threads);
  std::vector<std::thread> pool;
  const std::uint64_t span = (static_cast<std::uint64_t>(hi) - lo + threads - 1) / threads;
  for (unsigned t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      const std::uint64_t begin = lo + t * span;
      const std::uint64_t end = std::min<std::uint64_t>(hi, begin + span);
      for (std::uint64_t b = begin; b < end; ++b) {
        body(part[t], std::bit_cast<float>(static_cast<std::uint32_t>(b)));
      }
    });
  }
  for (auto& th : pool) th.join();
  Worst all;
  for (const Worst& w : part) all.merge(w);
  return all;
}

nlohmann::json to_json(const Worst& w) {
  return {{"inputs", w.count},
          {"max_abs_u", w.abs_u},
          {"max_abs_at", {w.abs_at[0], w.abs_at[1]}},
          {"max_ulps", w.ulps},
          {"max_ulps_at", {w.ulps_at[0], w.ulps_at[1]}}};
}

void print(const char* name, const Worst& w, const char* at) {
  std::printf(
      "%s %llu inputs  max |error| %.3f u at %s = (%.9g, %.9g)  max %.3f ulp at (%.9g, %.9g)\n",
      name, static_cast<unsigned long long>(w.count), w.abs_u, at, w.abs_at[0], w.abs_at[1], w.ulps,
      w.ulps_at[0], w.ulps_at[1]);
}

int run(int argc, char** argv) {
  CLI::App app{"the worst cases of shaders/lib/trig.glsl against the C library in double"};
  double max_x = 6433;
  std::uint64_t pairs = 1ULL << 26;
  std::string json_path;
  app.add_option("--max", max_x, "sin, cos: every float with |x| <= this")
      ->check(CLI::Range(0.0, 6433.0));
  app.add_option("--pairs", pairs, "atan2: random (y, x) pairs after the exhaustive line");
  app.add_option("--json", json_path, "write the worst cases here");
  CLI11_PARSE(app, argc, argv);

  PortableTrig<float> trig;
  const std::uint32_t top = std::bit_cast<std::uint32_t>(static_cast<float>(max_x)) + 1;
  auto both_signs = [&](auto f, auto exact) {
    return over_floats(0, top, [&](Worst& w, float x) {
      w.add(f(x), exact(double{x}), x, 0);
      w.add(f(-x), exact(-double{x}), -x, 0);
    });
  };
  const Worst sin = both_signs([&](float x) { return trig.portable_sin(x); },
                               [](double x) { return std::sin(x); });
  print("sin", sin, "x");
  const Worst cos = both_signs([&](float x) { return trig.portable_cos(x); },
                               [](double x) { return std::cos(x); });
  print("cos", cos, "x");

  // atan2: the line y = a, x = 1 and its reflections (every `every`-th a), then random pairs,
  // each pair given to `add`.
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<float> mantissa(-2.0F, 2.0F);
  std::uniform_int_distribution<int> exponent(-60, 60);
  const auto search_atan2 = [&](std::uint32_t every, std::uint64_t random_pairs,
                                const std::function<void(Worst&, float, float)>& add) {
    Worst w = over_floats(std::bit_cast<std::uint32_t>(0x1p-40F),
                          std::bit_cast<std::uint32_t>(1.0F) + 1, [&](Worst& part, float a) {
                            if (std::bit_cast<std::uint32_t>(a) % every != 0) return;
                            for (const auto& [y, x] : {std::pair{a, 1.0F}, std::pair{1.0F, a},
                                                       std::pair{a, -1.0F}, std::pair{1.0F, -a}}) {
                              add(part, y, x);
                            }
                          });
    for (std::uint64_t i = 0; i < random_pairs; ++i) {
      const float y = std::ldexp(mantissa(rng), exponent(rng));
      const float x = std::ldexp(mantissa(rng), exponent(rng));
      add(w, y, x);
    }
    return w;
  };
  const Worst atan2 = search_atan2(1, pairs, [&](Worst& w, float y, float x) {
    w.add(trig.portable_atan2(y, x), std::atan2(double{y}, double{x}), y, x);
  });
  print("atan2", atan2, "(y, x)");

  // atan2 on the worst conformant driver, under the adversary's patterns 0-3.
  PortableTrig<RulesFloat> rules;
  const Worst rules_atan2 = search_atan2(64, pairs / 16, [&](Worst& w, float y, float x) {
    for (std::uint64_t pattern = 0; pattern < 4; ++pattern) {
      Adversary::begin(pattern);
      const auto got = static_cast<float>(rules.portable_atan2(y, x));
      w.add(got, std::atan2(double{y}, double{x}), y, x);
    }
  });
  print("atan2 on the worst conformant driver", rules_atan2, "(y, x)");

  if (!json_path.empty()) {
    rotbench::write_output(std::filesystem::path(json_path),
                           nlohmann::json{{"max_x", max_x},
                                          {"sin", to_json(sin)},
                                          {"cos", to_json(cos)},
                                          {"atan2", to_json(atan2)},
                                          {"atan2_worst_conformant_driver", to_json(rules_atan2)}}
                                   .dump(2) +
                               "\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rotbench_trig_search: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "rotbench_trig_search: an unknown error\n");
  }
  return 1;
}
