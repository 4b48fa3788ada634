#include "mpbench/experiment/jsonl.hpp"

#include <simdjson.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <type_traits>
#include <unordered_map>

namespace mpb {
namespace {

using json = nlohmann::json;
using simdjson::dom::element;
using simdjson::dom::element_type;

// A JSON value of any shape, as nlohmann's (parameter objects).
json to_nlohmann(element e) {
  switch (e.type()) {
    case element_type::OBJECT: {
      simdjson::dom::object o;
      if (e.get_object().get(o) != simdjson::SUCCESS) return nullptr;
      json out = json::object();
      for (auto [key, value] : o) out[std::string(key)] = to_nlohmann(value);
      return out;
    }
    case element_type::ARRAY: {
      simdjson::dom::array a;
      if (e.get_array().get(a) != simdjson::SUCCESS) return nullptr;
      json out = json::array();
      for (element v : a) out.push_back(to_nlohmann(v));
      return out;
    }
    case element_type::INT64:
      return e.get_int64().value_unsafe();
    case element_type::UINT64:
      return e.get_uint64().value_unsafe();
    case element_type::DOUBLE:
      return e.get_double().value_unsafe();
    case element_type::STRING:
      return std::string(e.get_string().value_unsafe());
    case element_type::BOOL:
      return e.get_bool().value_unsafe();
    case element_type::NULL_VALUE:
      return nullptr;
  }
  return nullptr;
}

std::optional<int64_t> integer_of(element e) {
  switch (e.type()) {
    case element_type::INT64:
      return e.get_int64().value_unsafe();
    case element_type::UINT64: {
      const uint64_t u = e.get_uint64().value_unsafe();
      if (u > static_cast<uint64_t>(INT64_MAX)) return std::nullopt;
      return static_cast<int64_t>(u);
    }
    case element_type::DOUBLE: {
      const double d = e.get_double().value_unsafe();
      if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9.2e18)
        return static_cast<int64_t>(d);
      return std::nullopt;
    }
    default:
      return std::nullopt;
  }
}

std::optional<double> number_of(element e) {
  double d;
  if (e.get_double().get(d) != simdjson::SUCCESS) return std::nullopt;
  return d;
}

// A key that identifies a JSON value without formatting it (no number printing): type tags,
// string bytes and the bits of numbers.
void append_key(element e, std::string& key) {
  key.push_back(static_cast<char>(e.type()));
  switch (e.type()) {
    case element_type::OBJECT: {
      simdjson::dom::object o;
      if (e.get_object().get(o) != simdjson::SUCCESS) return;
      for (auto [k, v] : o) {
        key.append(k).push_back('\0');
        append_key(v, key);
      }
      key.push_back('}');
      return;
    }
    case element_type::ARRAY: {
      simdjson::dom::array a;
      if (e.get_array().get(a) != simdjson::SUCCESS) return;
      for (element v : a) append_key(v, key);
      key.push_back(']');
      return;
    }
    case element_type::STRING: {
      std::string_view s = e.get_string().value_unsafe();
      key.append(s).push_back('\0');
      return;
    }
    case element_type::INT64:
    case element_type::UINT64:
    case element_type::DOUBLE: {
      // The tape's 8 bytes: int64, uint64 or double bits, tagged by the type above.
      uint64_t bits = 0;
      if (e.type() == element_type::DOUBLE) {
        const double d = e.get_double().value_unsafe();
        std::memcpy(&bits, &d, sizeof bits);
      } else if (e.type() == element_type::INT64) {
        bits = static_cast<uint64_t>(e.get_int64().value_unsafe());
      } else {
        bits = e.get_uint64().value_unsafe();
      }
      key.append(reinterpret_cast<const char*>(&bits), sizeof bits);
      return;
    }
    case element_type::BOOL:
      key.push_back(e.get_bool().value_unsafe() ? '1' : '0');
      return;
    case element_type::NULL_VALUE:
      return;
  }
}

const char* type_name(const FieldMember& m) {
  return std::visit(
      [](auto p) -> const char* {
        using T = std::remove_reference_t<decltype(std::declval<TrialRecord>().*p)>;
        if constexpr (std::is_same_v<T, Text> || std::is_same_v<T, OptText>) return "a string";
        if constexpr (std::is_same_v<T, Int> || std::is_same_v<T, OptInt>) return "an integer";
        if constexpr (std::is_same_v<T, OptReal>) return "a number";
        if constexpr (std::is_same_v<T, Bool> || std::is_same_v<T, OptBool>) return "true or false";
        if constexpr (std::is_same_v<T, OptPoint>) return "an array [x, y, z]";
        if constexpr (std::is_same_v<T, OptEcs>) return "an object {density, clutter, structure}";
        if constexpr (std::is_same_v<T, Object>) return "a JSON object";
      },
      m);
}

}  // namespace

struct TrialLineReader::Impl {
  simdjson::dom::parser parser;
  std::unordered_map<std::string_view, size_t> field_index;
  // Parameter objects by their content (append_key): a file repeats a handful of them.
  std::unordered_map<std::string, json> objects;
  std::string key;  // reused buffer

  Impl() {
    const auto& fields = trial_fields();
    for (size_t i = 0; i < fields.size(); ++i) field_index.emplace(fields[i].name, i);
  }

  bool decode(element e, Text& out) {
    std::string_view s;
    if (e.get_string().get(s) != simdjson::SUCCESS) return false;
    out.assign(s);
    return true;
  }
  bool decode(element e, OptText& out) {
    std::string_view s;
    if (e.get_string().get(s) != simdjson::SUCCESS) return false;
    out = std::string(s);
    return true;
  }
  bool decode(element e, Int& out) {
    auto v = integer_of(e);
    if (v) out = *v;
    return v.has_value();
  }
  bool decode(element e, OptInt& out) {
    out = integer_of(e);
    return out.has_value();
  }
  bool decode(element e, OptReal& out) {
    out = number_of(e);
    return out.has_value();
  }
  bool decode(element e, Bool& out) { return e.get_bool().get(out) == simdjson::SUCCESS; }
  bool decode(element e, OptBool& out) {
    bool b;
    if (e.get_bool().get(b) != simdjson::SUCCESS) return false;
    out = b;
    return true;
  }
  bool decode(element e, OptPoint& out) {
    simdjson::dom::array a;
    if (e.get_array().get(a) != simdjson::SUCCESS || a.size() != 3) return false;
    std::array<double, 3> p{};
    size_t k = 0;
    for (element v : a) {
      auto d = number_of(v);
      if (!d) return false;
      p[k++] = *d;
    }
    out = p;
    return true;
  }
  bool decode(element e, OptEcs& out) {
    simdjson::dom::object o;
    if (e.get_object().get(o) != simdjson::SUCCESS) return false;
    EcsValue v;
    for (auto [key, value] : o) {
      double* target = key == "density"     ? &v.density
                       : key == "clutter"   ? &v.clutter
                       : key == "structure" ? &v.structure
                                            : nullptr;
      if (!target || value.is_null()) continue;
      auto d = number_of(value);
      if (!d) return false;
      *target = *d;
    }
    out = v;
    return true;
  }
  bool decode(element e, Object& out) {
    if (!e.is_object()) return false;
    key.clear();
    append_key(e, key);
    auto it = objects.find(key);
    if (it == objects.end()) {
      if (objects.size() > 4096) objects.clear();  // bounded; a miss only costs a conversion
      it = objects.emplace(key, to_nlohmann(e)).first;
    }
    out = it->second;
    return true;
  }
};

TrialLineReader::TrialLineReader() : impl_(std::make_unique<Impl>()) {}
TrialLineReader::~TrialLineReader() = default;

Result<TrialLine> TrialLineReader::parse(std::string_view text) {
  element doc;
  if (impl_->parser.parse(text.data(), text.size()).get(doc) != simdjson::SUCCESS)
    return Error{"parse", "not valid JSON"};
  simdjson::dom::object object;
  if (doc.get_object().get(object) != simdjson::SUCCESS)
    return Error{"parse", "a result line must be a JSON object"};
  const auto& fields = trial_fields();
  TrialLine line;
  for (auto [key, value] : object) {
    if (key == "artifacts" || key == "artifacts_deflated") {
      if (value.is_object())
        (key == "artifacts" ? line.artifacts : line.artifacts_deflated) = to_nlohmann(value);
      continue;
    }
    auto it = impl_->field_index.find(key);
    if (it == impl_->field_index.end() || value.is_null()) continue;
    const TrialField& f = fields[it->second];
    // value captured by copy: clang before 16 cannot capture a structured binding by reference
    const bool ok = std::visit(
        [&, element = value](auto p) { return impl_->decode(element, line.record.*p); }, f.member);
    if (!ok) {
      std::string message = "'";  // built step by step: GCC 12 warns (-Wrestrict) on a + chain
      message.append(f.name).append("' must be ").append(type_name(f.member));
      message.append(", got ").append(simdjson::minify(value).substr(0, 60));
      return Error{"parse", message};
    }
  }
  return line;
}

Result<TrialRecord> trial_record_from_json(const nlohmann::json& line) {
  TrialLineReader reader;
  auto parsed = reader.parse(line.dump());
  if (!parsed) return parsed.error();
  return std::move(parsed->record);
}

namespace {

// Calls each(text, number) for every line with something on it.
Status for_each_line(const std::string& path,
                     const std::function<Status(const std::string&, size_t)>& each) {
  std::ifstream in(path);
  if (!in) return Error{"io", "cannot open '" + path + "'"};
  std::string text;
  for (size_t number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (auto s = each(text, number); !s) return s;
  }
  return Ok{};
}

Error at(const std::string& path, size_t number, const Error& e) {
  return Error{e.code, path + ":" + std::to_string(number) + ": " + e.message};
}

}  // namespace

Result<std::vector<nlohmann::json>> read_jsonl(const std::string& path) {
  std::vector<nlohmann::json> lines;
  auto s = for_each_line(path, [&](const std::string& text, size_t number) -> Status {
    json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object())
      return at(path, number, Error{"parse", "not a JSON object"});
    lines.push_back(std::move(j));
    return Ok{};
  });
  if (!s) return s.error();
  return lines;
}

Status for_each_trial_line(const std::string& path, const LineVisitor& each) {
  TrialLineReader reader;
  return for_each_line(path, [&](const std::string& text, size_t number) -> Status {
    auto line = reader.parse(text);
    if (!line) return at(path, number, line.error());
    if (auto s = each(std::move(*line)); !s) return at(path, number, s.error());
    return Ok{};
  });
}

Result<std::vector<TrialRecord>> read_records(const std::string& path) {
  std::vector<TrialRecord> out;
  auto s = for_each_trial_line(path, [&](TrialLine&& line) -> Status {
    out.push_back(std::move(line.record));
    return Ok{};
  });
  if (!s) return s.error();
  return out;
}

}  // namespace mpb
