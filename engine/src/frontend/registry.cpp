#include "mpbench/frontend/registry.hpp"

#include "mpbench/core/registry.hpp"

namespace mpb {
namespace {

const Registry<FrontEnd>& registry() {
  // One line per planner, in the order tables list them.
  static const Registry<FrontEnd> kFrontEnds("front-end", {
  });
  return kFrontEnds;
}

}  // namespace

std::vector<std::string> frontend_names() { return registry().names(); }
Result<ParamSpecs> frontend_params(const std::string& name) { return registry().params(name); }
Result<std::unique_ptr<FrontEnd>> make_frontend(const std::string& name,
                                                const nlohmann::json& params) {
  return registry().make(name, params);
}

}  // namespace mpb
