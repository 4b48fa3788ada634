#include "mpbench/core/number_list.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "mpbench/core/limits.hpp"

namespace mpb {
namespace {

TEST(NumberParsing, DecimalNumbersInTheUsualForms) {
  EXPECT_EQ(parse_number("1"), 1.0);
  EXPECT_EQ(parse_number("-0.5"), -0.5);
  EXPECT_EQ(parse_number("+2.5"), 2.5);
  EXPECT_EQ(parse_number(".5"), 0.5);
  EXPECT_EQ(parse_number("-.5"), -0.5);
  EXPECT_EQ(parse_number("3e-2"), 3e-2);
  EXPECT_EQ(parse_number("1E3"), 1000.0);
  EXPECT_EQ(parse_number("0.1"), 0.1);  // correctly rounded, as strtod
}

TEST(NumberParsing, RefusesHexSpacesNonFiniteAndOutOfRange) {
  for (const char* bad :
       {"",    " 1",       "1 ",    "\t1",    "0x1p3",  "0x10",  "inf", "-inf", "nan",
        "NaN", "infinity", "1e400", "-1e400", "1e-400", "1,",    "1e",  "e5",   "--1",
        "+-1", "++1",      "+",     "-",      ".",      "1.5.2", "1d",  "١"})
    EXPECT_FALSE(parse_number(bad)) << "'" << bad << "'";
}

TEST(NumberParsing, IntegersAndSeeds) {
  EXPECT_EQ(parse_integer("-12", -100, 100), -12);
  EXPECT_EQ(parse_integer("+12", -100, 100), 12);
  EXPECT_FALSE(parse_integer("101", -100, 100));
  EXPECT_FALSE(parse_integer(" 5", 0, 10));
  EXPECT_FALSE(parse_integer("5 ", 0, 10));
  EXPECT_FALSE(parse_integer("1.0", 0, 10));
  EXPECT_FALSE(parse_integer("1e1", 0, 100));
  EXPECT_FALSE(parse_integer("0x5", 0, 10));
  EXPECT_FALSE(parse_integer("9223372036854775808", INT64_MIN, INT64_MAX));  // 2^63
  EXPECT_EQ(parse_integer("-9223372036854775808", INT64_MIN, INT64_MAX), INT64_MIN);

  EXPECT_EQ(parse_unsigned("9007199254740991", kMaxSeed), kMaxSeed);  // 2^53 - 1
  EXPECT_FALSE(parse_unsigned("9007199254740992", kMaxSeed));         // 2^53
  EXPECT_FALSE(parse_unsigned("18446744073709551616", UINT64_MAX));   // 2^64
  EXPECT_FALSE(parse_unsigned("-1", kMaxSeed));
  EXPECT_FALSE(parse_unsigned("+1", kMaxSeed));
  EXPECT_FALSE(parse_unsigned(" 1", kMaxSeed));
}

TEST(NumberParsing, ListsOfNumbers) {
  auto v = parse_number_list("0,-1.5,2e1");
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, (std::vector<double>{0, -1.5, 20}));
  EXPECT_FALSE(parse_number_list("1,,2"));
  EXPECT_FALSE(parse_number_list("1, 2"));
  EXPECT_FALSE(parse_number_list("1,0x2"));
  EXPECT_FALSE(parse_number_list(""));
  EXPECT_FALSE(parse_number_list("1,2,"));
}

}  // namespace
}  // namespace mpb
