#include "cli/arguments.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "common/error.hpp"

namespace rotbench {

namespace {

std::vector<std::string> split(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    out.emplace_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

[[noreturn]] void bad_points(std::string_view text, std::string_view why) {
  throw Error(ExitCode::usage, "--points '" + std::string(text) + "': " + std::string(why));
}

std::uint64_t parse_unsigned(std::string_view whole, std::string_view digits) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec == std::errc::result_out_of_range) bad_points(whole, "too large");
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    bad_points(whole, "expected a positive whole number such as 65536, 1M, 16Mi or 2^20");
  }
  return v;
}

std::uint64_t checked_multiply(std::string_view whole, std::uint64_t a, std::uint64_t b) {
  if (b != 0 && a > std::numeric_limits<std::uint64_t>::max() / b) bad_points(whole, "too large");
  return a * b;
}

}  // namespace

std::size_t parse_points(std::string_view text) {
  if (text.empty()) bad_points(text, "empty");
  if (text.front() == '-') bad_points(text, "must be positive");
  std::uint64_t value = 0;
  if (const auto caret = text.find('^'); caret != std::string_view::npos) {
    const std::uint64_t base = parse_unsigned(text, text.substr(0, caret));
    const std::uint64_t exponent = parse_unsigned(text, text.substr(caret + 1));
    value = 1;
    for (std::uint64_t i = 0; i < exponent && value != 0; ++i)
      value = checked_multiply(text, value, base);
    if (exponent > 0 && base == 0) value = 0;
  } else if (const auto e = text.find_first_of("eE"); e != std::string_view::npos) {
    const std::uint64_t mantissa = parse_unsigned(text, text.substr(0, e));
    const std::uint64_t exponent = parse_unsigned(text, text.substr(e + 1));
    value = mantissa;
    for (std::uint64_t i = 0; i < exponent; ++i) value = checked_multiply(text, value, 10);
  } else {
    struct Suffix {
      std::string_view text;
      std::uint64_t factor;
    };
    constexpr Suffix kSuffixes[] = {{"Ki", 1ULL << 10}, {"Mi", 1ULL << 20}, {"Gi", 1ULL << 30},
                                    {"K", 1000},        {"M", 1000000},     {"G", 1000000000}};
    std::uint64_t factor = 1;
    std::string_view digits = text;
    for (const Suffix& s : kSuffixes) {
      if (text.size() > s.text.size() && text.ends_with(s.text)) {
        factor = s.factor;
        digits = text.substr(0, text.size() - s.text.size());
        break;
      }
    }
    value = checked_multiply(text, parse_unsigned(text, digits), factor);
  }
  if (value == 0) bad_points(text, "must be at least 1");
  if (value > (1ULL << 48)) bad_points(text, "larger than 2^48 points");
  return static_cast<std::size_t>(value);
}

std::vector<std::size_t> parse_point_list(std::string_view text) {
  std::vector<std::size_t> out;
  for (const std::string& s : split(text)) out.push_back(parse_points(s));
  return out;
}

std::vector<double> parse_numbers(std::string_view text, std::size_t count, std::string_view flag) {
  std::vector<double> out;
  for (const std::string& s : split(text)) {
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) {
      throw Error(ExitCode::usage,
                  std::string(flag) + " '" + std::string(text) + "': '" + s + "' is not a number");
    }
    if (!std::isfinite(v)) {
      throw Error(ExitCode::usage,
                  std::string(flag) + " '" + std::string(text) + "': '" + s + "' is not finite");
    }
    out.push_back(v);
  }
  if (out.size() != count) {
    throw Error(ExitCode::usage, std::string(flag) + " '" + std::string(text) + "': expected " +
                                     std::to_string(count) + " comma-separated numbers");
  }
  return out;
}

std::vector<std::string> match_names(std::string_view text, const std::vector<std::string>& known,
                                     std::string_view what) {
  std::vector<std::string> out;
  for (const std::string& pattern : split(text)) {
    bool any = false;
    for (const std::string& name : known) {
      if (fnmatch(pattern.c_str(), name.c_str(), 0) == 0) {
        any = true;
        if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
      }
    }
    if (!any) {
      std::string list;
      for (const std::string& k : known) list.append(list.empty() ? "" : ", ").append(k);
      std::string message = "unknown ";
      message.append(what)
          .append(" '")
          .append(pattern)
          .append("' (known: ")
          .append(list)
          .append(")");
      throw Error(ExitCode::usage, message);
    }
  }
  return out;
}

}  // namespace rotbench
