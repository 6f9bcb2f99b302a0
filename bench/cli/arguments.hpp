// Parsing of the values given on the command line: point counts, numbers and name lists.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace rotbench {

// "65536", "1M" (10^6), "16Mi" (2^24), "2^20", "1e6". Throws Error(usage) naming the text for
// zero, negative, fractional, non-numeric or overflowing input.
std::size_t parse_points(std::string_view text);
std::vector<std::size_t> parse_point_list(std::string_view text);

// Comma-separated finite numbers, exactly `count` of them; `flag` names the option in errors.
std::vector<double> parse_numbers(std::string_view text, std::size_t count, std::string_view flag);

// Comma-separated names; each may be a glob (fnmatch) over `known`. Throws Error(usage) naming
// what matched nothing.
std::vector<std::string> match_names(std::string_view text, const std::vector<std::string>& known,
                                     std::string_view what);

}  // namespace rotbench
