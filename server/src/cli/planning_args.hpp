#pragma once
// The options `frontend` and `plan` share: one problem and the front-end's budget.
#include "cli/args.hpp"
#include "mpbench/frontend/frontend.hpp"

namespace mpb::cli {

// --start x,y,z --goal x,y,z [--seed S] [--budget-ms B] [--budget-iters N]; the map is the
// caller's to set.
FrontEndRequest read_planning_request(Args& args);

}  // namespace mpb::cli
