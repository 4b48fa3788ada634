#include "mpbench/core/limits.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "mpbench/core/limit_fields.hpp"
#include "mpbench/core/number_list.hpp"

namespace mpb {
namespace {

constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();

TEST(Limits, DefaultsAreValidAndBrokenOnesAreNamed) {
  EXPECT_FALSE(AdmissionLimits{}.invalid());
  AdmissionLimits l;
  l.max_grid_cells = 0;
  ASSERT_TRUE(l.invalid());
  EXPECT_NE(l.invalid()->find("max_grid_cells"), std::string::npos);
  l = {};
  l.min_resolution = 2;
  l.max_resolution = 1;
  EXPECT_TRUE(l.invalid());
  l = {};
  l.max_maps = uint64_t{1} << 40;  // map indices are ints
  EXPECT_TRUE(l.invalid());
}

TEST(Limits, CheckedArithmeticRefusesWhatDoesNotFitIn64Bits) {
  EXPECT_EQ(checked_mul(uint64_t{1} << 32, uint64_t{1} << 31), uint64_t{1} << 63);
  EXPECT_FALSE(checked_mul(uint64_t{1} << 32, uint64_t{1} << 32));
  EXPECT_EQ(checked_add(kMax - 1, 1), kMax);
  EXPECT_FALSE(checked_add(kMax, 1));
  EXPECT_EQ(saturating_mul(uint64_t{1} << 40, uint64_t{1} << 40), kMax);
  EXPECT_EQ(saturating_mul(0, kMax), 0u);
  // 42,950 map sets of 100,000 maps wrap a 32-bit count (issue 14, item 15); 64 bits do not.
  EXPECT_EQ(saturating_mul(42950, 100000), 4295000000u);
}

TEST(Limits, GridDimsFollowTheCoveringRuleAndNeverWrap) {
  auto d = grid_dims({20, 10, 5}, 0.1);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(*d, Eigen::Vector3i(200, 100, 50));
  EXPECT_EQ(*grid_dims({0, 0.05, 0.1000001}, 0.1), Eigen::Vector3i(1, 1, 2));
  // The radius of issue 14's poison pill: 2^21 x 2^21 x 2^22 cells, whose product is 2^64.
  auto wrap = grid_dims({20, 20, 40}, 9.5367431640625e-06);
  ASSERT_TRUE(wrap.ok());
  EXPECT_EQ(*wrap, Eigen::Vector3i(1 << 21, 1 << 21, 1 << 22));
  EXPECT_EQ(grid_cells(*wrap), kMax);  // saturates instead of wrapping to 0
  // An axis beyond an int, a non-finite box or resolution: errors, not undefined casts.
  EXPECT_EQ(grid_dims({1e12, 1, 1}, 0.1).error().code, kLimitExceeded);
  EXPECT_FALSE(grid_dims({1, 1, 1}, 1e-300).ok());
  EXPECT_FALSE(grid_dims({1, 1, 1}, 0).ok());
  EXPECT_FALSE(grid_dims({1, 1, 1}, std::numeric_limits<double>::quiet_NaN()).ok());
  EXPECT_FALSE(grid_dims({std::numeric_limits<double>::infinity(), 1, 1}, 0.1).ok());
  EXPECT_FALSE(grid_dims({-1, 1, 1}, 0.1).ok());
}

TEST(Limits, RefusalsNameTheLimitAndTheValue) {
  AdmissionLimits l;
  l.max_grid_cells = 1000;
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  EXPECT_TRUE(admit_box("g", origin, {1, 1, 1}, 0.1, l).ok());  // exactly 1000 cells
  auto over = admit_box("planning grid", origin, {1, 1, 1.01}, 0.1, l);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.error().code, kLimitExceeded);
  EXPECT_EQ(over.error().message,
            "planning grid: 10 x 10 x 11 = 1100 cells exceeds max_grid_cells = 1000");
  // Issue 14's poison pill (radius 9.5e-6 m) is refused by its resolution already ...
  auto pill = admit_box("ECS grid", origin, {20, 20, 40}, 9.5367431640625e-06, AdmissionLimits{});
  ASSERT_FALSE(pill.ok());
  EXPECT_EQ(pill.error().message,
            "ECS grid: resolution 9.537e-06 m is below min_resolution = 0.001 m");
  // ... and with that floor lowered, by its 2^64 cells, which do not wrap to 0.
  AdmissionLimits fine;
  fine.min_resolution = 1e-9;
  auto wrapped = admit_box("ECS grid", origin, {20, 20, 40}, 9.5367431640625e-06, fine);
  ASSERT_FALSE(wrapped.ok());
  EXPECT_EQ(wrapped.error().message,
            "ECS grid: 2097152 x 2097152 x 4194304 = 1.845e+19 cells exceeds max_grid_cells = "
            "50000000");

  auto count = admit_count("trials", "max_trials", 5000001, 5000000);
  ASSERT_FALSE(count.ok());
  EXPECT_EQ(count.error().message, "trials: 5000001 exceeds max_trials = 5000000");
  EXPECT_TRUE(admit_count("trials", "max_trials", 5000000, 5000000).ok());
}

TEST(Limits, ResolutionsAndCoordinatesOutOfRangeAreRefused) {
  const AdmissionLimits l;
  const Eigen::Vector3i one(1, 1, 1);
  EXPECT_FALSE(admit_grid("g", Eigen::Vector3d::Zero(), one, 1e-300, l).ok());
  EXPECT_NE(admit_grid("g", Eigen::Vector3d::Zero(), one, 1e-300, l)
                .error()
                .message.find("min_resolution"),
            std::string::npos);
  EXPECT_FALSE(admit_grid("g", Eigen::Vector3d::Zero(), one, 419430.4 * 1e3, l).ok());
  EXPECT_TRUE(admit_grid("g", Eigen::Vector3d(1e6, 0, 0), one, 0.1, l).ok());
  // 1e12 m from the origin at 0.1 m: 1e13 cells away, beyond what a double resolves.
  EXPECT_FALSE(admit_grid("g", Eigen::Vector3d(1e12, 0, 0), one, 0.1, l).ok());
  EXPECT_FALSE(
      admit_grid("g", Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0, 0), one, 0.1, l)
          .ok());
}

TEST(Limits, AMapAdmitsItsPlanningGridItsEcsGridAndItsInflation) {
  const AdmissionLimits l;
  const Eigen::Vector3d o = Eigen::Vector3d::Zero(), paper(20, 10, 5);
  EXPECT_TRUE(admit_map("m", o, paper, {0.1, 0.2, 0.3}, l).ok());
  // The planning grid passes, the ECS grid at a tiny robot radius does not (item 11's 0.01 m).
  auto ecs = admit_map("m", o, {200, 200, 50}, {1.0, 0.01, 0.3}, l);
  ASSERT_FALSE(ecs.ok());
  EXPECT_NE(ecs.error().message.find("ECS grid"), std::string::npos);
  // 200 x 200 x 50 m at 0.02 m is 2.5e11 cells (item 11).
  auto planning = admit_map("m", o, {200, 200, 50}, {0.02, 0.2, 0.3}, l);
  ASSERT_FALSE(planning.ok());
  EXPECT_NE(planning.error().message.find("planning grid"), std::string::npos);
  // Inflation in cells: 2 m at 0.01 m is 200 cells.
  auto inflation = admit_map("m", o, {1, 1, 1}, {0.01, 0.2, 2.0}, l);
  ASSERT_FALSE(inflation.ok());
  EXPECT_NE(inflation.error().message.find("max_inflation_cells"), std::string::npos);
}

}  // namespace
}  // namespace mpb

namespace mpb {
namespace {

// The server hands its limits to its task workers as flags: every field, exactly.
TEST(LimitFields, ArgsCarryEveryLimitExactly) {
  AdmissionLimits l;
  l.max_grid_cells = 1234567;
  l.max_trials = 10'000'000'000ull;
  l.min_resolution = 0.1 + 0.2;  // not a short decimal
  l.max_budget_ms = 777.125;
  const auto args = admission_limit_args(l);
  ASSERT_EQ(args.size(), 2 * admission_limit_fields().size());
  AdmissionLimits back;
  for (size_t i = 0; i < args.size(); i += 2) {
    const auto& f = admission_limit_fields()[i / 2];
    EXPECT_EQ(args[i], std::string("--") + f.flag);
    if (const auto* integer = std::get_if<uint64_t AdmissionLimits::*>(&f.member)) {
      const auto v = parse_unsigned(args[i + 1], UINT64_MAX);
      ASSERT_TRUE(v) << args[i + 1];
      back.*(*integer) = *v;
    } else {
      const auto v = parse_number(args[i + 1]);
      ASSERT_TRUE(v) << args[i + 1];
      back.*std::get<double AdmissionLimits::*>(f.member) = *v;
    }
  }
  EXPECT_EQ(back.max_grid_cells, l.max_grid_cells);
  EXPECT_EQ(back.max_trials, l.max_trials);
  EXPECT_EQ(back.min_resolution, l.min_resolution);
  EXPECT_EQ(back.max_budget_ms, l.max_budget_ms);
  EXPECT_EQ(back.max_resolution, l.max_resolution);
  EXPECT_EQ(back.max_cloud_points, l.max_cloud_points);
}

}  // namespace
}  // namespace mpb
