#include "mpbench/experiment/trial_record.hpp"

#include <cmath>
#include <type_traits>

namespace mpb {
namespace {

using json = nlohmann::json;

// --- one place per value type: its JSON form ----------------------------------------------

json encode(const Text& v) {
  return v;
}
json encode(const OptText& v) {
  return v ? json(*v) : json(nullptr);
}
json encode(Int v) {
  return v;
}
json encode(const OptInt& v) {
  return v ? json(*v) : json(nullptr);
}
json encode(const OptReal& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}
json encode(Bool v) {
  return v;
}
json encode(const OptBool& v) {
  return v ? json(*v) : json(nullptr);
}
json encode(const OptPoint& v) {
  return v ? json::array({(*v)[0], (*v)[1], (*v)[2]}) : json(nullptr);
}
json encode(const OptEcs& v) {
  if (!v) return nullptr;
  return {{"density", v->density}, {"clutter", v->clutter}, {"structure", v->structure}};
}
json encode(const Object& v) {
  return v;
}

// --- one place per value type: its flat columns --------------------------------------------

struct ColumnShape {
  ColumnKind kind;
  std::vector<const char*> suffixes;  // empty: one column named after the field
};

template <typename T>
ColumnShape shape_of() {
  if constexpr (std::is_same_v<T, Text> || std::is_same_v<T, OptText>)
    return {ColumnKind::text, {}};
  if constexpr (std::is_same_v<T, Int> || std::is_same_v<T, OptInt>)
    return {ColumnKind::integer, {}};
  if constexpr (std::is_same_v<T, OptReal>) return {ColumnKind::real, {}};
  if constexpr (std::is_same_v<T, Bool> || std::is_same_v<T, OptBool>)
    return {ColumnKind::boolean, {}};
  if constexpr (std::is_same_v<T, OptPoint>) return {ColumnKind::real, {"_x", "_y", "_z"}};
  if constexpr (std::is_same_v<T, OptEcs>)
    return {ColumnKind::real, {"_density", "_clutter", "_structure"}};
  if constexpr (std::is_same_v<T, Object>) return {ColumnKind::json, {}};
}

constexpr double EcsValue::*kEcsComponents[] = {&EcsValue::density, &EcsValue::clutter,
                                                &EcsValue::structure};

FlatValue flat_of(const Text& v, int) {
  return v;
}
FlatValue flat_of(const OptText& v, int) {
  return v ? FlatValue(*v) : FlatValue();
}
FlatValue flat_of(Int v, int) {
  return v;
}
FlatValue flat_of(const OptInt& v, int) {
  return v ? FlatValue(*v) : FlatValue();
}
FlatValue flat_of(const OptReal& v, int) {
  return v && std::isfinite(*v) ? FlatValue(*v) : FlatValue();
}
FlatValue flat_of(Bool v, int) {
  return v;
}
FlatValue flat_of(const OptBool& v, int) {
  return v ? FlatValue(*v) : FlatValue();
}
FlatValue flat_of(const OptPoint& v, int c) {
  return v ? FlatValue((*v)[c]) : FlatValue();
}
FlatValue flat_of(const OptEcs& v, int c) {
  return v ? FlatValue((*v).*kEcsComponents[c]) : FlatValue();
}
FlatValue flat_of(const Object& v, int) {
  return v.is_null() ? FlatValue()
                     : FlatValue(v.dump(-1, ' ', false, json::error_handler_t::replace));
}

// Setters from a non-null flat value; false on a kind mismatch.
bool set_from(Text& out, const FlatValue& v, int) {
  if (auto s = std::get_if<std::string>(&v)) return out = *s, true;
  return false;
}
bool set_from(OptText& out, const FlatValue& v, int) {
  if (auto s = std::get_if<std::string>(&v)) return out = *s, true;
  return false;
}
bool set_from(Int& out, const FlatValue& v, int) {
  if (auto i = std::get_if<int64_t>(&v)) return out = *i, true;
  return false;
}
bool set_from(OptInt& out, const FlatValue& v, int) {
  if (auto i = std::get_if<int64_t>(&v)) return out = *i, true;
  return false;
}
std::optional<double> number_of(const FlatValue& v) {
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  return std::nullopt;
}
bool set_from(OptReal& out, const FlatValue& v, int) {
  auto d = number_of(v);
  if (d) out = *d;
  return d.has_value();
}
std::optional<bool> bool_of(const FlatValue& v) {
  if (auto b = std::get_if<bool>(&v)) return *b;
  if (auto i = std::get_if<int64_t>(&v)) return *i != 0;
  return std::nullopt;
}
bool set_from(Bool& out, const FlatValue& v, int) {
  auto b = bool_of(v);
  if (b) out = *b;
  return b.has_value();
}
bool set_from(OptBool& out, const FlatValue& v, int) {
  auto b = bool_of(v);
  if (b) out = *b;
  return b.has_value();
}
bool set_from(OptPoint& out, const FlatValue& v, int c) {
  auto d = number_of(v);
  if (!d) return false;
  if (!out) out = std::array<double, 3>{0, 0, 0};
  (*out)[c] = *d;
  return true;
}
bool set_from(OptEcs& out, const FlatValue& v, int c) {
  auto d = number_of(v);
  if (!d) return false;
  if (!out) out = EcsValue{};
  (*out).*kEcsComponents[c] = *d;
  return true;
}
bool set_from(Object& out, const FlatValue& v, int) {
  auto s = std::get_if<std::string>(&v);
  if (!s) return false;
  json j = json::parse(*s, nullptr, false);
  if (j.is_discarded()) return false;
  out = std::move(j);
  return true;
}

template <typename T>
void reset(T& out) {
  out = T{};
}

// --- JSON schema of each value type ---------------------------------------------------------

template <typename T>
json schema_of() {
  auto nullable = [](json s) {
    s["nullable"] = true;
    return s;
  };
  if constexpr (std::is_same_v<T, Text>) return {{"type", "string"}};
  if constexpr (std::is_same_v<T, OptText>) return nullable({{"type", "string"}});
  if constexpr (std::is_same_v<T, Int>) return {{"type", "integer"}};
  if constexpr (std::is_same_v<T, OptInt>) return nullable({{"type", "integer"}});
  if constexpr (std::is_same_v<T, OptReal>) return nullable({{"type", "number"}});
  if constexpr (std::is_same_v<T, Bool>) return {{"type", "boolean"}};
  if constexpr (std::is_same_v<T, OptBool>) return nullable({{"type", "boolean"}});
  if constexpr (std::is_same_v<T, OptPoint>)
    return nullable(
        {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}});
  if constexpr (std::is_same_v<T, OptEcs>)
    return nullable({{"type", "object"},
                     {"properties",
                      {{"density", {{"type", "number"}}},
                       {"clutter", {{"type", "number"}}},
                       {"structure", {{"type", "number"}}}}}});
  if constexpr (std::is_same_v<T, Object>) return nullable({{"type", "object"}});
}

template <typename F>
auto visit_member(const TrialField& f, F&& fn) {
  return std::visit(
      [&](auto p) {
        using T = std::remove_reference_t<decltype(std::declval<TrialRecord>().*p)>;
        return fn(p, static_cast<T*>(nullptr));
      },
      f.member);
}

}  // namespace

const std::vector<TrialField>& trial_fields() {
  static const std::vector<TrialField> fields = {
#define MPB_TRIAL_ROW(name, type, unit, role, description) \
  {#name, &TrialRecord::name, unit, FieldRole::role, description},
      MPB_TRIAL_FIELDS(MPB_TRIAL_ROW)
#undef MPB_TRIAL_ROW
  };
  return fields;
}

const TrialField* find_trial_field(std::string_view name) {
  for (const auto& f : trial_fields())
    if (f.name == name) return &f;
  return nullptr;
}

const std::vector<FlatColumn>& flat_columns() {
  static const std::vector<FlatColumn> columns = [] {
    std::vector<FlatColumn> out;
    const auto& fields = trial_fields();
    for (size_t i = 0; i < fields.size(); ++i)
      visit_member(fields[i], [&](auto, auto* type) {
        const ColumnShape shape = shape_of<std::remove_pointer_t<decltype(type)>>();
        const std::string name(fields[i].name);
        if (shape.suffixes.empty()) {
          out.push_back({name, shape.kind, i, -1});
        } else {
          for (int c = 0; c < static_cast<int>(shape.suffixes.size()); ++c)
            out.push_back({name + shape.suffixes[c], shape.kind, i, c});
        }
      });
    return out;
  }();
  return columns;
}

FlatValue flat_value(const TrialRecord& r, const FlatColumn& column) {
  return std::visit([&](auto p) { return flat_of(r.*p, column.component); },
                    trial_fields()[column.field].member);
}

bool set_flat_value(TrialRecord& r, const FlatColumn& column, const FlatValue& value) {
  return std::visit(
      [&](auto p) {
        if (std::holds_alternative<std::monostate>(value)) {
          // A point or ECS value is null when none of its columns has a value: a null component
          // leaves the others alone.
          if (column.component < 0) reset(r.*p);
          return true;
        }
        return set_from(r.*p, value, column.component);
      },
      trial_fields()[column.field].member);
}

nlohmann::json to_json(const TrialRecord& r) {
  json out = json::object();
  for (const auto& f : trial_fields())
    out[std::string(f.name)] = std::visit([&](auto p) { return encode(r.*p); }, f.member);
  return out;
}

nlohmann::json trial_json_schema() {
  json properties = json::object();
  json required = json::array();
  for (const auto& f : trial_fields()) {
    json s = visit_member(
        f, [](auto, auto* type) { return schema_of<std::remove_pointer_t<decltype(type)>>(); });
    s["description"] = std::string(f.description);
    if (!f.unit.empty()) s["x-unit"] = std::string(f.unit);
    if (!s.value("nullable", false)) required.push_back(std::string(f.name));
    properties[std::string(f.name)] = std::move(s);
  }
  return {{"type", "object"}, {"properties", properties}, {"required", required}};
}

const std::vector<std::string>& timing_fields() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& f : trial_fields())
      if (f.role == FieldRole::timing) out.emplace_back(f.name);
    return out;
  }();
  return names;
}

}  // namespace mpb
