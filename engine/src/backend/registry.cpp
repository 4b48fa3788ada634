#include "mpbench/backend/registry.hpp"

#include "mpbench/backend/altro.hpp"
#include "mpbench/backend/gcopter.hpp"
#include "mpbench/core/registry.hpp"

namespace mpb {
namespace {

const Registry<BackEnd>& registry() {
  static const Registry<BackEnd> kBackEnds("back-end", {
      registry_entry<BackEnd, GcopterBackEnd>("gcopter"),
      registry_entry<BackEnd, AltroBackEnd>("altro"),
  });
  return kBackEnds;
}

}  // namespace

std::vector<std::string> backend_names() {
  return registry().names();
}
Result<ParamSpecs> backend_params(const std::string& name) {
  return registry().params(name);
}
Result<std::unique_ptr<BackEnd>> make_backend(const std::string& name,
                                              const nlohmann::json& params) {
  return registry().make(name, params);
}

}  // namespace mpb
