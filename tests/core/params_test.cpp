#include "mpbench/core/params.hpp"

#include <gtest/gtest.h>

namespace mpb {
namespace {

const ParamSpecs kSpecs = {
    {"range", 1.0, 0.1, 10.0, "m; steering step", false, {}},
    {"iterations", 100, 1, 1000, "cap", true, {}},
    {"objective", 0, 0, 1, "what to minimise", false, {"length", "time"}},
};

TEST(Params, DefaultsWhenNothingGiven) {
  auto v = resolve_params(kSpecs, nullptr, "test");
  ASSERT_TRUE(v.ok());
  EXPECT_DOUBLE_EQ(v->get("range"), 1.0);
  EXPECT_EQ(v->get_int("iterations"), 100);
  EXPECT_EQ(v->get_choice("objective"), "length");
}

TEST(Params, GivenValuesOverrideAndRoundTripThroughJson) {
  auto v = resolve_params(kSpecs, {{"range", 2.5}, {"objective", "time"}}, "test");
  ASSERT_TRUE(v.ok());
  auto again = resolve_params(kSpecs, v->to_json(), "test");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->to_json(), v->to_json());
  EXPECT_EQ(v->to_json()["objective"], "time");
}

TEST(Params, RejectsUnknownKeysNamingThem) {
  auto v = resolve_params(kSpecs, {{"rnage", 2.0}}, "rrtstar");
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error().message.find("'rnage'"), std::string::npos);
  EXPECT_NE(v.error().message.find("rrtstar"), std::string::npos);
}

TEST(Params, RejectsOutOfRangeWrongTypeAndFractionalIntegers) {
  EXPECT_FALSE(resolve_params(kSpecs, {{"range", 11.0}}, "t").ok());
  EXPECT_FALSE(resolve_params(kSpecs, {{"range", "far"}}, "t").ok());
  EXPECT_FALSE(resolve_params(kSpecs, {{"iterations", 2.5}}, "t").ok());
  EXPECT_FALSE(resolve_params(kSpecs, {{"objective", "energy"}}, "t").ok());
  EXPECT_FALSE(resolve_params(kSpecs, nlohmann::json::array(), "t").ok());
}

}  // namespace
}  // namespace mpb
