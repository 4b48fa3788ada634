#pragma once
// --planners FILE: the operator's external planners (docs/planners.md), registered before the
// spec is read. Commands that plan (run, plan, frontend, serve, worker) take it.
#include "cli/args.hpp"

namespace mpb::cli {

// Loads the file when the option is given; a UsageError names what is wrong with it.
void load_planners_option(Args& args);

}  // namespace mpb::cli
