#pragma once
// The trial record: one typed struct, described once. MPB_TRIAL_FIELDS below is the field table
// (name, type, unit, role, description); the struct's members, the JSON result
// line, the flat columns (database columns and CSV header), the JSON schema of the API and the
// fixture all come from it, and tests/experiment/trial_record_test.cpp fails when one of them
// disagrees. Adding a field is one row here (docs/experiments.md, "Adding a field").
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace mpb {

// The value types a field may have. Each has one JSON form and one flat (tabular) form:
using Text = std::string;                    // string; one text column
using OptText = std::optional<std::string>;  // string or null
using Int = int64_t;                         // integer; one integer column
using OptInt = std::optional<int64_t>;       // integer or null
using OptReal = std::optional<double>;       // number or null (never NaN: non-finite is null)
using Bool = bool;                           // true/false; one boolean column (0/1)
using OptBool = std::optional<bool>;         // true/false or null
using OptPoint = std::optional<std::array<double, 3>>;  // [x, y, z] or null; columns name_x/y/z
struct EcsValue {                                       // {density, clutter, structure} or null;
  double density = 0, clutter = 0, structure = 0;       // columns name_density/clutter/structure
  bool operator==(const EcsValue&) const = default;
};
using OptEcs = std::optional<EcsValue>;
using Object = nlohmann::json;  // a JSON object (or null); one text column holding the JSON

// What a field is for, beyond being recorded:
//   mean    a Table II metric: averaged over the successful trials of each planner pair
//           (GET /api/experiments/{id}/summary, `mpbench summarize`);
//   timing  a wall-clock measurement: it differs between runs, so determinism checks skip it.
enum class FieldRole { none, mean, timing };

// clang-format off
//  name                  type      unit         role    description
#define MPB_TRIAL_FIELDS(X) \
  X(experiment,           Text,     "",          none,   "the spec's name") \
  X(task_index,           Int,      "",          none,   "index of the task (map, problem, front-end) in the experiment's fixed order") \
  X(backend_index,        Int,      "",          none,   "index of the back-end in the spec's back-ends") \
  X(map_index,            Int,      "",          none,   "index of the map in the spec") \
  X(map_uid,              Text,     "",          none,   "content id of the map: the same map has the same id in every shard and run") \
  X(map_kind,             Text,     "",          none,   "maze, obstacle, real, file or db") \
  X(map_params,           Object,   "",          none,   "the map's generator parameters as drawn (ranges resolved)") \
  X(map_seed,             Int,      "",          none,   "the map's generator seed") \
  X(ecs,                  OptEcs,   "",          none,   "ECS of the map at the robot radius; null when the map could not be made") \
  X(map_origin,           OptPoint, "m",         none,   "the map's lower corner; null when the map could not be made") \
  X(map_size,             OptPoint, "m",         none,   "the map's extent along x, y, z") \
  X(resolution,           OptReal,  "m",         none,   "planning grid the map was rasterised at (with kind, params and seed it regenerates the map)") \
  X(inflation,            OptReal,  "m",         none,   "obstacle inflation of the front-end's and the corridor's map") \
  X(goal_threshold,       OptReal,  "m",         none,   "distance at which a front-end path reaches the goal") \
  X(problem_index,        Int,      "",          none,   "start/goal pair of the map (maze: 0 is the fixed pair)") \
  X(start,                OptPoint, "m",         none,   "start position; null when the map has no such problem") \
  X(goal,                 OptPoint, "m",         none,   "goal position; null when the map has no such problem") \
  X(frontend,             Text,     "",          none,   "front-end name") \
  X(backend,              Text,     "",          none,   "back-end name") \
  X(seed,                 Int,      "",          none,   "trial seed (53 bits) given to both planners") \
  X(frontend_params,      Object,   "",          none,   "the front-end's parameters as resolved: every declared parameter, defaults filled in") \
  X(backend_params,       Object,   "",          none,   "the back-end's parameters as resolved") \
  X(sim_params,           Object,   "",          none,   "the simulator's settings and vehicle as resolved; null when not simulated") \
  X(robot,                Object,   "",          none,   "robot limits both planners and the simulator used") \
  X(budget_ms,            OptReal,  "ms",        none,   "wall-clock front-end budget; null when an iteration budget was given") \
  X(budget_iters,         OptInt,   "",          none,   "iteration budget of the front-end; null for a wall-clock budget") \
  X(frontend_success,     OptBool,  "",          none,   "the front-end found a path") \
  X(frontend_reason,      OptText,  "",          none,   "why the front-end failed (status: detail); empty on success") \
  X(frontend_ms,          OptReal,  "ms",        timing, "front-end wall-clock time (an external planner's own report)") \
  X(frontend_roundtrip_ms, OptReal, "ms",        timing, "external front-ends: wall time from writing the request to reading the answer (frontend_ms is the planner's own report); null for built-in ones") \
  X(frontend_length_m,    OptReal,  "m",         none,   "length of the front-end path") \
  X(frontend_expansions,  OptInt,   "",          none,   "front-end node expansions or samples") \
  X(frontend_duration_s,  OptReal,  "s",         none,   "duration of a kinodynamic front-end's plan") \
  X(corridor_ms,          OptReal,  "ms",        timing, "safe flight corridor construction time") \
  X(polytopes,            OptInt,   "",          none,   "polytopes in the corridor") \
  X(backend_success,      OptBool,  "",          none,   "the back-end reported a feasible trajectory") \
  X(backend_reason,       OptText,  "",          none,   "why the back-end failed (status: detail); empty on success") \
  X(backend_ms,           OptReal,  "ms",        timing, "back-end wall-clock time (an external back-end's own report)") \
  X(backend_roundtrip_ms, OptReal,  "ms",        timing, "external back-ends: wall time from writing the request to reading the answer (backend_ms is the back-end's own report); null for built-in ones") \
  X(backend_iterations,   OptInt,   "",          none,   "back-end solver iterations") \
  X(backend_cost,         OptReal,  "",          none,   "back-end objective at the solution") \
  X(backend_violation,    OptReal,  "",          none,   "largest constraint violation the back-end reports") \
  X(success,              Bool,     "",          none,   "back-end solved, collision-free against the un-inflated map with the robot radius, within v_max and thrust limits, and flown without diverging or touching an obstacle") \
  X(collision,            Bool,     "",          none,   "the optimised trajectory touches an obstacle (robot radius)") \
  X(failure_stage,        Text,     "",          none,   "first stage that failed: map, problem, frontend, corridor, backend, collision, limits or flight (the simulated flight diverged or its path touches an obstacle); empty on success") \
  X(failure_reason,       Text,     "",          none,   "why that stage failed") \
  X(duration_s,           OptReal,  "s",         mean,   "trajectory duration") \
  X(jerk_integral,        OptReal,  "m^2/s^5",   mean,   "integral of the squared jerk over the trajectory") \
  X(max_speed,            OptReal,  "m/s",       none,   "largest speed along the trajectory") \
  X(max_thrust,           OptReal,  "N",         none,   "largest total thrust along the trajectory") \
  X(min_clearance_m,      OptReal,  "m",         none,   "smallest distance from the trajectory to an obstacle cell or the floor") \
  X(tracking_error_m,     OptReal,  "m",         mean,   "simulator: time mean of the distance from the flown to the planned position (the paper's tracking error, docs/simulator.md)") \
  X(max_tracking_error_m, OptReal,  "m",         none,   "simulator: largest distance from the flown to the planned position") \
  X(rotor_cubed_integral, OptReal,  "(rad/s)^3 s", mean, "simulator: integral over the flight of the sum of the four rotor speeds cubed, rad/s (the paper's RPM^3 column, docs/simulator.md)") \
  X(rpm3_mean,            OptReal,  "(rad/s)^3", mean,   "simulator: the same divided by the flight time") \
  X(saturated_fraction,   OptReal,  "",          none,   "simulator: share of physics steps with a rotor command clipped to the speed range") \
  X(sim_diverged,         OptBool,  "",          none,   "simulator: the flight diverged from the reference")
// clang-format on

struct TrialRecord {
#define MPB_TRIAL_MEMBER(name, type, unit, role, description) type name{};
  MPB_TRIAL_FIELDS(MPB_TRIAL_MEMBER)
#undef MPB_TRIAL_MEMBER
};

// One row of the table, with a pointer to its member.
using FieldMember = std::variant<Text TrialRecord::*, OptText TrialRecord::*, Int TrialRecord::*,
                                 OptInt TrialRecord::*, OptReal TrialRecord::*, Bool TrialRecord::*,
                                 OptBool TrialRecord::*, OptPoint TrialRecord::*,
                                 OptEcs TrialRecord::*, Object TrialRecord::*>;

struct TrialField {
  std::string_view name;
  FieldMember member;
  std::string_view unit;
  FieldRole role;
  std::string_view description;
};
const std::vector<TrialField>& trial_fields();
const TrialField* find_trial_field(std::string_view name);

// The flat (tabular) view: one scalar per column. Points and ECS values spread over three
// columns, objects become one JSON text column. The database's trial columns and the CSV's
// columns are exactly these, in this order.
enum class ColumnKind { text, integer, real, boolean, json };
struct FlatColumn {
  std::string name;  // "frontend_ms", "start_x", "ecs_density", "map_params"
  ColumnKind kind;
  size_t field;        // index into trial_fields()
  int component = -1;  // for points and ECS values: 0, 1, 2
};
const std::vector<FlatColumn>& flat_columns();
// A flat cell's value: null, bool, integer, double, string (text) or a JSON value (json kind).
using FlatValue = std::variant<std::monostate, bool, int64_t, double, std::string>;
FlatValue flat_value(const TrialRecord& r, const FlatColumn& column);
// Sets the column's part of the record; the value must be of the column's kind or null
// (json columns take the JSON text). False when it is not. Start from a default record: a
// point or ECS value stays null unless one of its columns has a value.
bool set_flat_value(TrialRecord& r, const FlatColumn& column, const FlatValue& value);

// The result line: every field, in table order, null where a stage did not run.
nlohmann::json to_json(const TrialRecord& r);
// (Reading a line back into a record: jsonl.hpp, TrialLineReader.)

// JSON Schema (OpenAPI 3 flavour) of the result line, with each field's unit and description.
nlohmann::json trial_json_schema();

// Keys whose values depend on wall-clock timing; determinism checks ignore them.
const std::vector<std::string>& timing_fields();

}  // namespace mpb
