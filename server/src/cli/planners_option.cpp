#include "cli/planners_option.hpp"

#include "mpbench/backend/registry.hpp"
#include "mpbench/frontend/external.hpp"

namespace mpb::cli {

void load_planners_option(Args& args) {
  const auto path = args.option("planners");
  if (!path) return;
  if (auto loaded = load_planners_file(*path, backend_names()); !loaded)
    throw UsageError("--planners: " + loaded.error().message);
}

}  // namespace mpb::cli
