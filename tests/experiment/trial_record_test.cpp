// The field table is the one description of a trial: the struct, the JSON line, the flat
// columns (database, CSV), the JSON schema and the docs must all agree with it. The database,
// CSV, OpenAPI and fixture halves are in tests/db and tests/server.
#include "mpbench/experiment/trial_record.hpp"

#include "mpbench/experiment/jsonl.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <set>
#include <sstream>

namespace mpb {
namespace {

using json = nlohmann::json;

// A record with every field set to a value of its type that differs from the default.
TrialRecord every_field_set(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-5, 5);
  TrialRecord r;
  int n = 0;
  for (const auto& f : trial_fields()) {
    ++n;
    std::visit(
        [&](auto member) {
          auto& v = r.*member;
          using T = std::remove_reference_t<decltype(v)>;
          if constexpr (std::is_same_v<T, Text> || std::is_same_v<T, OptText>)
            v = std::string(f.name) + "-" + std::to_string(n);
          else if constexpr (std::is_same_v<T, Int> || std::is_same_v<T, OptInt>)
            v = static_cast<int64_t>(rng() >> 11);
          else if constexpr (std::is_same_v<T, OptReal>)
            v = u(rng);
          else if constexpr (std::is_same_v<T, Bool> || std::is_same_v<T, OptBool>)
            v = true;
          else if constexpr (std::is_same_v<T, OptPoint>)
            v = std::array<double, 3>{u(rng), u(rng), u(rng)};
          else if constexpr (std::is_same_v<T, OptEcs>)
            v = EcsValue{u(rng), u(rng), u(rng)};
          else if constexpr (std::is_same_v<T, Object>)
            v = json{{"k", n}, {"nested", {{"x", u(rng)}}}};
        },
        f.member);
  }
  return r;
}

TEST(TrialRecord, NamesAreUniqueSnakeCaseAndDescribed) {
  std::set<std::string_view> names;
  for (const auto& f : trial_fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << "duplicate field " << f.name;
    EXPECT_FALSE(f.description.empty()) << f.name;
    for (char c : f.name) EXPECT_TRUE(std::islower(c) || std::isdigit(c) || c == '_') << f.name;
  }
  std::set<std::string> columns;
  for (const auto& c : flat_columns())
    EXPECT_TRUE(columns.insert(c.name).second) << "two flat columns named " << c.name;
}

TEST(TrialRecord, JsonLineHasEveryFieldAndRoundTrips) {
  const TrialRecord r = every_field_set(1);
  const json line = to_json(r);
  EXPECT_EQ(line.size(), trial_fields().size());
  for (const auto& f : trial_fields())
    EXPECT_FALSE(line.at(std::string(f.name)).is_null()) << f.name << " was not written";
  auto back = trial_record_from_json(line);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(to_json(*back), line);
}

TEST(TrialRecord, DefaultRecordWritesNullForStagesThatDidNotRun) {
  const json line = to_json(TrialRecord{});
  EXPECT_TRUE(line["frontend_ms"].is_null());
  EXPECT_TRUE(line["start"].is_null());
  EXPECT_EQ(line["success"], false);
  EXPECT_EQ(line["failure_stage"], "");
  auto back = trial_record_from_json(line);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(to_json(*back), line);
}

TEST(TrialRecord, FlatColumnsRoundTripEveryField) {
  const TrialRecord r = every_field_set(2);
  TrialRecord copy;
  for (const auto& c : flat_columns())
    ASSERT_TRUE(set_flat_value(copy, c, flat_value(r, c))) << c.name;
  EXPECT_EQ(to_json(copy), to_json(r));
  // Every field is covered by at least one column.
  std::set<size_t> covered;
  for (const auto& c : flat_columns()) covered.insert(c.field);
  EXPECT_EQ(covered.size(), trial_fields().size());
}

TEST(TrialRecord, WrongTypesAreErrorsNamingTheKeyAndOldLinesStillRead) {
  auto bad = trial_record_from_json({{"frontend_ms", "fast"}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("'frontend_ms' must be a number"), std::string::npos)
      << bad.error().message;
  EXPECT_FALSE(trial_record_from_json({{"start", {1, 2}}}).ok());
  EXPECT_FALSE(trial_record_from_json({{"seed", 1.5}}).ok());
  // A line of an older version: fewer keys (and keys since removed) read fine.
  auto old = trial_record_from_json({{"frontend", "jps"}, {"success", true}, {"gone", 1}});
  ASSERT_TRUE(old.ok());
  EXPECT_EQ(old->frontend, "jps");
  EXPECT_TRUE(old->success);
  EXPECT_FALSE(old->frontend_ms);
}

// The schema describes what to_json writes: same keys, and each value has the schema's type.
TEST(TrialRecord, JsonSchemaMatchesTheLine) {
  const json schema = trial_json_schema();
  const json line = to_json(every_field_set(3));
  const json empty = to_json(TrialRecord{});
  ASSERT_EQ(schema["properties"].size(), line.size());
  for (const auto& [key, value] : line.items()) {
    ASSERT_TRUE(schema["properties"].contains(key)) << key;
    const json& s = schema["properties"][key];
    const std::string type = s["type"];
    const bool matches =
        (type == "string" && value.is_string()) ||
        (type == "integer" && value.is_number_integer()) ||
        (type == "number" && value.is_number()) || (type == "boolean" && value.is_boolean()) ||
        (type == "array" && value.is_array()) || (type == "object" && value.is_object());
    EXPECT_TRUE(matches) << key << " is " << value.dump() << ", schema says " << type;
    const bool required = std::find(schema["required"].begin(), schema["required"].end(), key) !=
                          schema["required"].end();
    EXPECT_EQ(required, !empty[key].is_null()) << key << ": required iff never null";
  }
}

TEST(TrialRecord, TimingFieldsAreTheWallClockMeasurements) {
  const auto& timing = timing_fields();
  EXPECT_EQ(
      std::set<std::string>(timing.begin(), timing.end()),
      (std::set<std::string>{"frontend_ms", "frontend_roundtrip_ms", "corridor_ms", "backend_ms",
                             "backend_roundtrip_ms"}));
}

// docs/experiments.md lists every field of the record with its unit (the table there is what
// a reader of a result line has).
TEST(TrialRecord, DocsListEveryField) {
  std::ifstream in(std::string(MPBENCH_SOURCE_DIR) + "/docs/experiments.md");
  ASSERT_TRUE(in) << "docs/experiments.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string docs = text.str();
  for (const auto& f : trial_fields()) {
    std::string quoted(1, '`');
    quoted.append(f.name).push_back('`');
    EXPECT_NE(docs.find(quoted), std::string::npos)
        << "docs/experiments.md does not list the field " << quoted;
  }
}

}  // namespace
}  // namespace mpb
