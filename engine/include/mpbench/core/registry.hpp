#pragma once
// A name -> factory table shared by the front-end and back-end registries. Each component
// declares `static ParamSpecs param_specs()` and a constructor taking resolved ParamValues.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"

namespace mpb {

template <typename Base>
struct RegistryEntry {
  std::string name;
  ParamSpecs (*params)();
  std::unique_ptr<Base> (*make)(const ParamValues&);
};

template <typename Base, typename Concrete>
RegistryEntry<Base> registry_entry(std::string name) {
  return {
      std::move(name), &Concrete::param_specs,
      [](const ParamValues& v) -> std::unique_ptr<Base> { return std::make_unique<Concrete>(v); }};
}

template <typename Base>
class Registry {
 public:
  explicit Registry(std::string what, std::vector<RegistryEntry<Base>> entries)
      : what_(std::move(what)), entries_(std::move(entries)) {}

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.name);
    return out;
  }
  Result<ParamSpecs> params(const std::string& name) const {
    if (const auto* e = find(name)) return e->params();
    return unknown(name);
  }
  Result<std::unique_ptr<Base>> make(const std::string& name, const nlohmann::json& given) const {
    const auto* e = find(name);
    if (!e) return unknown(name);
    auto values = resolve_params(e->params(), given, name);
    if (!values) return values.error();
    return e->make(*values);
  }

 private:
  const RegistryEntry<Base>* find(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }
  Error unknown(const std::string& name) const {
    std::string known;
    for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
    return invalid_argument("unknown " + what_ + " '" + name + "' (known: " + known + ")");
  }
  std::string what_;
  std::vector<RegistryEntry<Base>> entries_;
};

}  // namespace mpb
