#include "mpbench/frontend/registry.hpp"

#include "mpbench/core/registry.hpp"
#include "mpbench/frontend/astar.hpp"
#include "mpbench/frontend/dispersion.hpp"
#include "mpbench/frontend/jps.hpp"
#include "mpbench/frontend/mpl.hpp"
#include "mpbench/frontend/rrtstar.hpp"
#include "mpbench/frontend/sst.hpp"

namespace mpb {
namespace {

const Registry<FrontEnd>& registry() {
  // One line per planner, in the order tables list them.
  static const Registry<FrontEnd> kFrontEnds(
      "front-end", {
                       registry_entry<FrontEnd, JpsFrontEnd>("jps"),
                       registry_entry<FrontEnd, RrtStarFrontEnd>("rrtstar"),
                       registry_entry<FrontEnd, MplFrontEnd>("mpl"),
                       registry_entry<FrontEnd, SstFrontEnd>("sst"),
                       registry_entry<FrontEnd, DispersionFrontEnd>("dispersion"),
                       registry_entry<FrontEnd, AstarFrontEnd>("astar"),
                   });
  return kFrontEnds;
}

}  // namespace

std::vector<std::string> frontend_names() {
  return registry().names();
}
Result<ParamSpecs> frontend_params(const std::string& name) {
  return registry().params(name);
}
Result<std::unique_ptr<FrontEnd>> make_frontend(const std::string& name,
                                                const nlohmann::json& params) {
  return registry().make(name, params);
}

}  // namespace mpb
