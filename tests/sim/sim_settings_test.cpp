#include "mpbench/sim/sim_settings.hpp"

#include <gtest/gtest.h>

namespace mpb {
namespace {

TEST(SimSettings, DefaultsAreThePapersSetUp) {
  const auto o = parse_sim_options(nullptr);
  ASSERT_TRUE(o) << o.error().message;
  EXPECT_EQ(o->physics_rate_hz, 1000);
  EXPECT_EQ(o->control_rate_hz, 100);
  EXPECT_EQ(o->motor_time_constant_s, 0.05);
  EXPECT_EQ(o->min_rotor_speed_rpm, 1500);
  EXPECT_EQ(o->max_rotor_speed_rpm, 17096);
  EXPECT_EQ(o->drag_coefficient, 0);
  EXPECT_EQ(o->position_noise_m, 0);
  EXPECT_EQ(o->gust_force_n, 0);
  EXPECT_EQ(o->controller, ControllerStyle::kr_so3);
  // Every declared name appears in the canonical JSON and nothing else does.
  const nlohmann::json j = sim_options_to_json(*o);
  EXPECT_EQ(j.size(), sim_param_specs().size());
  for (const ParamSpec& s : sim_param_specs()) EXPECT_TRUE(j.contains(s.name)) << s.name;
}

TEST(SimSettings, RoundTripsThroughJson) {
  const nlohmann::json given = {{"control_rate_hz", 250},  {"physics_rate_hz", 2000},
                                {"gust_force_n", 1.5},     {"position_noise_m", 0.01},
                                {"controller", "lee"},     {"motor_time_constant_s", 0},
                                {"drag_coefficient", 0.2}, {"max_rotor_speed_rpm", 20000}};
  const auto o = parse_sim_options(given);
  ASSERT_TRUE(o) << o.error().message;
  EXPECT_EQ(o->control_rate_hz, 250);
  EXPECT_EQ(o->controller, ControllerStyle::lee);
  const nlohmann::json canonical = sim_options_to_json(*o);
  for (const auto& [key, value] : given.items()) EXPECT_EQ(canonical[key], value) << key;
  const auto again = parse_sim_options(canonical);
  ASSERT_TRUE(again);
  EXPECT_EQ(sim_options_to_json(*again), canonical);
}

TEST(SimSettings, NamesTheOffendingKey) {
  auto message = [](const nlohmann::json& j) {
    const auto o = parse_sim_options(j);
    EXPECT_FALSE(o);
    return o ? std::string() : o.error().message;
  };
  EXPECT_EQ(message({{"rate_hz", 500}}).rfind("simulation: unknown parameter 'rate_hz'", 0), 0u);
  EXPECT_EQ(message({{"control_rate_hz", 0}}),
            "simulation: 'control_rate_hz' must be in [1, 100000], got 0");
  EXPECT_NE(message({{"control_rate_hz", 300}}).find("must divide physics_rate_hz"),
            std::string::npos);
  EXPECT_NE(message({{"controller", "pid"}}).find("must be one of kr_so3, lee"), std::string::npos);
  EXPECT_NE(message({{"gust_force_n", "strong"}}).find("must be a number"), std::string::npos);
  EXPECT_NE(message(nlohmann::json::array()).find("must be a JSON object"), std::string::npos);
}

}  // namespace
}  // namespace mpb
