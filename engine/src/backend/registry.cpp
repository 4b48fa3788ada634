#include "mpbench/backend/registry.hpp"

#include "mpbench/backend/altro.hpp"
#include "mpbench/backend/external.hpp"
#include "mpbench/backend/gcopter.hpp"
#include "mpbench/core/registry.hpp"

namespace mpb {
namespace {

const Registry<BackEnd>& registry() {
  static const Registry<BackEnd> kBackEnds("back-end",
                                           {
                                               registry_entry<BackEnd, GcopterBackEnd>("gcopter"),
                                               registry_entry<BackEnd, AltroBackEnd>("altro"),
                                           });
  return kBackEnds;
}

}  // namespace

std::vector<std::string> backend_names() {
  return registry().names();
}
std::vector<std::string> known_backend_names() {
  std::vector<std::string> out = registry().names();
  for (auto& name : external_backend_names()) out.push_back(std::move(name));
  return out;
}
Result<ParamSpecs> backend_params(const std::string& name) {
  if (is_external_backend(name)) return external_backend_params(name);
  return registry().params(name);
}
Result<std::unique_ptr<BackEnd>> make_backend(const std::string& name,
                                              const nlohmann::json& params) {
  if (is_external_backend(name)) return make_external_backend(name, params);
  return registry().make(name, params);
}

}  // namespace mpb
