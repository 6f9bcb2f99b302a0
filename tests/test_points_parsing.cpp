#include <gtest/gtest.h>

#include "cli/arguments.hpp"
#include "common/error.hpp"

namespace rotbench {
namespace {

TEST(PointsParsing, AcceptsCountsSuffixesAndPowers) {
  EXPECT_EQ(parse_points("65536"), 65536U);
  EXPECT_EQ(parse_points("1M"), 1000000U);
  EXPECT_EQ(parse_points("16Mi"), 16777216U);
  EXPECT_EQ(parse_points("4Ki"), 4096U);
  EXPECT_EQ(parse_points("2^20"), 1048576U);
  EXPECT_EQ(parse_points("1e6"), 1000000U);
  EXPECT_EQ(parse_point_list("1,63,64"), (std::vector<std::size_t>{1, 63, 64}));
}

TEST(PointsParsing, RejectsBadCountsWithUsageErrors) {
  for (const char* bad :
       {"0", "-5", "1.5", "abc", "", "1Q", "99999999999999999999", "2^64", "1e30", "3,,4"}) {
    try {
      parse_point_list(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::usage) << bad;
      EXPECT_NE(std::string(e.what()).find("--points"), std::string::npos) << e.what();
    }
  }
}

TEST(NameMatching, GlobsMatchAndUnknownNamesAreNamed) {
  const std::vector<std::string> known{"copy", "mat3", "quat_fast", "quat_sandwich"};
  EXPECT_EQ(match_names("quat_*", known, "kernel"),
            (std::vector<std::string>{"quat_fast", "quat_sandwich"}));
  EXPECT_EQ(match_names("mat3,copy", known, "kernel"), (std::vector<std::string>{"mat3", "copy"}));
  try {
    match_names("mat4", known, "kernel");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown kernel 'mat4'"), std::string::npos);
  }
}

}  // namespace
}  // namespace rotbench
