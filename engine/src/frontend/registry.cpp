#include "mpbench/frontend/registry.hpp"

#include "mpbench/core/registry.hpp"
#include "mpbench/frontend/astar.hpp"
#include "mpbench/frontend/dispersion.hpp"
#include "mpbench/frontend/external.hpp"
#include "mpbench/frontend/jps.hpp"
#include "mpbench/frontend/mpl.hpp"
#include "mpbench/frontend/ompl_geometric.hpp"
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
std::vector<std::string> known_frontend_names() {
  std::vector<std::string> out = registry().names();
  out.insert(out.end(), ompl_geometric_names().begin(), ompl_geometric_names().end());
  for (auto& name : external_frontend_names()) out.push_back(std::move(name));
  return out;
}
Result<ParamSpecs> frontend_params(const std::string& name) {
  if (is_ompl_geometric_name(name)) return ompl_geometric_params(name);
  if (is_external_frontend(name)) return external_frontend_params(name);
  return registry().params(name);
}
Result<std::unique_ptr<FrontEnd>> make_frontend(const std::string& name,
                                                const nlohmann::json& params) {
  if (is_ompl_geometric_name(name)) return make_ompl_geometric(name, params);
  if (is_external_frontend(name)) return make_external_frontend(name, params);
  return registry().make(name, params);
}

}  // namespace mpb
